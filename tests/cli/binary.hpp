// Runs the orthorl binary under test (ORTHORL_BINARY), or another program such as a script of
// tools/, as a user would, with its stdout and stderr kept apart: what a CLI test of one command
// needs. Paths come from the test process's scratch directory (tests/scratch.hpp).
#pragma once

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>

#include <filesystem>
#include <string>
#include <vector>

#include "tests/scratch.hpp"
#include "tensor/atomic_file.hpp"

extern char** environ;

namespace orthorl::testing {

struct Output {
  int status = -1;  // the exit status, or 128 + the signal that killed it
  std::string out;  // stdout
  std::string err;  // stderr
};

// program args... (found on PATH), in the directory cwd unless empty, stdin from /dev/null; its
// output goes through files in the scratch directory.
inline Output run_program(const std::string& program, const std::vector<std::string>& args,
                          const std::string& cwd = "") {
  const std::string out = scratch_path("program.stdout"), err = scratch_path("program.stderr");
  std::vector<std::string> all = {program};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&fa, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (!cwd.empty()) posix_spawn_file_actions_addchdir_np(&fa, cwd.c_str());
  pid_t pid = 0;
  Output o;
  const int spawned = posix_spawnp(&pid, all[0].c_str(), &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (spawned != 0) return o;
  int status = 0;
  ::waitpid(pid, &status, 0);
  o.status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  o.out = read_file(out);
  o.err = read_file(err);
  return o;
}

// orthorl args...
inline Output run_binary(const std::vector<std::string>& args) {
  return run_program(ORTHORL_BINARY, args);
}

// The lines of a text, without their newlines.
inline std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  size_t start = 0;
  while (start < text.size()) {
    const size_t end = text.find('\n', start);
    out.push_back(text.substr(start, end == std::string::npos ? end : end - start));
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return out;
}

// A fresh scratch path for a test's run directory or files (scratch_path, "cli_" + name).
inline std::string scratch_dir(const std::string& name) { return scratch_path("cli_" + name); }

}  // namespace orthorl::testing
