// Comparing two run directories byte for byte, leaving out what holds wall-clock time.
#pragma once

#include <sstream>
#include <string>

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

}  // namespace orthorl::testing
