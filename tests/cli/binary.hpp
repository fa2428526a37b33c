// Running the orthorl binary under test (ORTHORL_BINARY), or another program such as a script
// of tools/, as a test's child process: to its end with its stdout and stderr kept apart, as a
// user would (run_program, run_binary), or started with its output in a log, to be waited for
// or killed while it runs (start_process, wait_exit, wait_for). Paths come from the test
// process's scratch directory (tests/scratch.hpp). Used by tests/cli and tests/examples.
#pragma once

#include <doctest/doctest.h>
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>

#include <chrono>
#include <filesystem>
#include <functional>
#include <string>
#include <thread>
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

// Starts `binary args...`, stdout and stderr appended to log; returns the pid.
inline pid_t start_process(const std::string& binary, const std::vector<std::string>& args,
                           const std::string& log) {
  std::vector<std::string> all = {binary};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  pid_t pid = 0;
  REQUIRE(posix_spawn(&pid, all[0].c_str(), &fa, nullptr, argv.data(), environ) == 0);
  posix_spawn_file_actions_destroy(&fa);
  return pid;
}

// The exit status of a child, or 128 + the signal that ended it.
inline int wait_exit(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// Polls cond every 5 ms for up to `seconds`; true as soon as it holds.
inline bool wait_for(const std::function<bool()>& cond, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    if (cond()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

}  // namespace orthorl::testing
