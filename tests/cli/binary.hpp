// Running the orthorl binary from a test with its stdout and stderr kept apart, as a user's
// shell would redirect them to files.
#pragma once

#include <doctest/doctest.h>
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>

#include <filesystem>
#include <string>
#include <vector>

#include "tensor/atomic_file.hpp"

extern char** environ;

namespace orthorl::testing {

struct BinaryResult {
  int code = -1;    // exit status, or 128 + the signal that killed it
  std::string out;  // stdout
  std::string err;  // stderr
};

// Runs `orthorl args...` to its end, stdout and stderr into files next to `scratch`.
inline BinaryResult run_binary(const std::vector<std::string>& args, const std::string& scratch) {
  std::vector<std::string> all = {ORTHORL_BINARY};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::string out = scratch + ".stdout", err = scratch + ".stderr";
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&fa, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = 0;
  REQUIRE(posix_spawn(&pid, all[0].c_str(), &fa, nullptr, argv.data(), environ) == 0);
  posix_spawn_file_actions_destroy(&fa);
  int status = 0;
  ::waitpid(pid, &status, 0);
  BinaryResult r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = read_file(out);
  r.err = read_file(err);
  return r;
}

// A fresh scratch path in the temporary directory.
inline std::string scratch_dir(const std::string& name) {
  const auto p = std::filesystem::temp_directory_path() / ("orthorl_cli_" + name);
  std::filesystem::remove_all(p);
  return p.string();
}

}  // namespace orthorl::testing
