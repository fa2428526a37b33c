// Comparing two run directories byte for byte, leaving out what holds wall-clock time.
#pragma once

#include <sstream>
#include <string>

#include "nn/checkpoint.hpp"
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

// Every checkpoint entry but those holding wall-clock time (counters, writer), as bytes.
inline std::string state_without_wall(const std::string& dir) {
  const auto ck = nn::Checkpoint::load(dir + "/checkpoint/state.ckpt");
  nn::Checkpoint rest;
  for (const auto& name : ck.names())
    if (name != "counters" && name != "writer") rest.put(name, ck.entry(name));
  return rest.serialize();
}

}  // namespace orthorl::testing
