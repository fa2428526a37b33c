// Progress through the real binary with stderr redirected to a file: plain lines, no carriage
// returns, stdout unchanged; --quiet turns it off.
#include <doctest/doctest.h>

#include <regex>

#include "binary.hpp"

using orthorl::testing::run_binary;
using orthorl::testing::scratch_dir;

namespace {

std::vector<std::string> tiny_train(const std::string& out) {
  return {"train", "--k", "2", "--steps", "4000", "--set", "num_evals=20", "--set", "test_envs=2",
          "--set", "buffer_size=1000", "--out", out};
}

int count(const std::string& text, const std::regex& re) {
  return int(std::distance(std::sregex_iterator(text.begin(), text.end(), re),
                           std::sregex_iterator()));
}

// The one line train prints on stdout.
const std::regex kTrainResult(
    "^CartPole-v1 dqn fixed k=2 seed 0: final eval return [0-9.]+ after 4000 steps in "
    "[0-9.]+ s\n$");

}  // namespace

TEST_CASE("train redirected to a file prints a plain progress line every tenth of the run") {
  const std::string out = scratch_dir("progress_train");
  const auto r = run_binary(tiny_train(out));
  REQUIRE(r.status == 0);
  CHECK(std::regex_match(r.out, kTrainResult));
  CHECK(r.err.find('\r') == std::string::npos);
  CHECK(r.err.find('\x1b') == std::string::npos);
  // 20 evaluations: a line at every second one, the last at the end of the run.
  const std::regex line(
      "CartPole-v1 seed 0: [0-9]+/4000 steps \\([0-9]+%\\), [0-9]+ steps/s, eval return "
      "[-0-9.na]+, ETA [0-9hms?]+\n");
  CHECK(count(r.err, line) == 10);
  CHECK(r.err.find("4000/4000 steps (100%)") != std::string::npos);
}

TEST_CASE("train --quiet prints no progress and the same stdout") {
  const std::string out = scratch_dir("progress_quiet");
  auto args = tiny_train(out);
  args.push_back("--quiet");
  const auto r = run_binary(args);
  REQUIRE(r.status == 0);
  CHECK(std::regex_match(r.out, kTrainResult));
  CHECK(r.err.empty());
}

TEST_CASE("a sweep redirected to a file prints a line as each run ends; --quiet none") {
  const std::string out = scratch_dir("progress_sweep");
  std::vector<std::string> sweep = {"sweep", "--k", "none,2", "--seeds", "1", "--steps", "2000",
                                    "--set", "num_evals=2", "--set", "test_envs=2", "--set",
                                    "buffer_size=500", "--jobs", "2", "--out", out};
  auto r = run_binary(sweep);
  REQUIRE(r.status == 0);
  CHECK(r.out.find("2 runs, 0 already finished, 2 finished now") != std::string::npos);
  CHECK(r.err.find('\r') == std::string::npos);
  const std::regex line("sweep " + out +
                        ": [12]/2 done, [01] running, [0-9hms]+(, ETA [0-9hms]+)?; "
                        "finished CartPole-v1/(none|fixed-k2)/seed0\n");
  CHECK(count(r.err, line) == 2);
  CHECK(r.err.find("2/2 done, 0 running") != std::string::npos);
  // A rerun skips both, quietly: stdout says so, stderr holds nothing.
  sweep.push_back("--quiet");
  r = run_binary(sweep);
  REQUIRE(r.status == 0);
  CHECK(r.out.find("2 already finished") != std::string::npos);
  CHECK(r.err.empty());
}
