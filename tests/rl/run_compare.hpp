// Comparing two run directories byte for byte, leaving out what holds wall-clock time.
#pragma once

#include <doctest/doctest.h>

#include <sstream>
#include <string>

#include "rl/core/run.hpp"
#include "tensor/archive.hpp"
#include "tensor/atomic_file.hpp"

namespace orthorl::testing {

// metrics.csv without the wall-clock columns (wall_seconds, steps_per_second).
inline std::string metrics_without_wall(const std::string& dir) {
  std::stringstream in(read_file(dir + "/metrics.csv")), out;
  for (std::string line; std::getline(in, line);) {
    std::stringstream cells(line);
    int c = 0;
    for (std::string cell; std::getline(cells, cell, ','); ++c)
      if (c != 1 && c != 2) out << cell << ',';
    out << '\n';
  }
  return out.str();
}

// Every checkpoint field but those holding wall-clock time (and the config, which records the
// thread count), as one string of names and bytes.
inline std::string state_without_wall(const std::string& dir) {
  const Archive ck = Archive::load(dir + "/checkpoint/state.ckpt");
  std::string out;
  for (const auto& [name, bytes] : ck.entries())
    if (name != "config" && name != "wall" && name != "last_row_wall" &&
        name.rfind("writer/", 0) != 0)
      out += name + "=" + bytes + "\n";
  return out;
}

// Two run directories that must hold the same run: metrics.csv but for its wall-clock columns,
// every evaluation episode, and the checkpoint's state.
inline void check_same_run(const std::string& a, const std::string& b) {
  CHECK(metrics_without_wall(a) == metrics_without_wall(b));
  CHECK(read_file(a + "/eval_episodes.csv") == read_file(b + "/eval_episodes.csv"));
  CHECK(state_without_wall(a) == state_without_wall(b));
}

// train(options) run to its end in `full`, and in `cut` stopped after stop_at env steps, then
// resumed: the same run. Returns the stopped part's result, for the caller's own checks.
template <typename Train>
rl::TrainResult check_resume_identical(Train train, const std::string& full, const std::string& cut,
                                       int64_t stop_at) {
  const rl::TrainResult whole = train(rl::TrainOptions{full});
  rl::TrainOptions stop{cut};
  stop.stop_at_steps = stop_at;
  const rl::TrainResult first = train(stop);
  CHECK(first.status == "interrupted");
  rl::TrainOptions again{cut};
  again.resume = true;
  const rl::TrainResult rest = train(again);
  CHECK(rest.status == "finished");
  CHECK(rest.final_eval_return == whole.final_eval_return);
  check_same_run(full, cut);
  return first;
}

// The last metrics row's value in `column` of a finished train() call.
inline double last_metric(const rl::TrainResult& r, const std::string& column) {
  for (size_t i = 0; i < r.columns.size(); ++i)
    if (r.columns[i] == column) return r.metrics.back()[i];
  FAIL("no column " << column);
  return 0;
}

}  // namespace orthorl::testing
