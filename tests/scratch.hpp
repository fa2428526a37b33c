// Scratch paths of this test process's own: <temp>/orthorl-test-<pid>/<name>. Test runs of two
// checkouts on one machine, or two suites at once, never share a path. The test main removes
// the directory when every test passed, and keeps it for a look when one failed.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <string>

namespace orthorl::testing {

inline std::filesystem::path scratch_root() {
  return std::filesystem::temp_directory_path() / ("orthorl-test-" + std::to_string(::getpid()));
}

// A fresh path `name` in the scratch directory (removed if it is there; its parent made).
inline std::string scratch_path(const std::string& name) {
  const std::filesystem::path p = scratch_root() / name;
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p.parent_path());
  return p.string();
}

}  // namespace orthorl::testing
