// The two errors orthorl raises on purpose, and what the command does with each.
//
//   InputError  bad input: a flag, a config value, an env id or option, a file the user wrote or
//               pointed at. The message names the bad value and what is accepted. Exit status 2.
//   RunError    a run that failed for another reason: a diverged loss, a corrupt or foreign
//               checkpoint, an I/O error. Exit status 1.
// Anything else that escapes (ORTHORL_CHECK's contract violations, std::bad_alloc) is a failure
// too, exit status 1. A stop by signal is not an error: the run checkpoints and exits 3.
#pragma once

#include <stdexcept>
#include <string>

namespace orthorl {

struct InputError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

struct RunError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Throws InputError with msg when cond is false: checks of what a user wrote or pointed at.
#define ORTHORL_CHECK_INPUT(cond, msg)                          \
  do {                                                          \
    if (!(cond)) throw ::orthorl::InputError(std::string() + msg); \
  } while (0)

// Exit statuses of the orthorl command.
inline constexpr int kExitFailed = 1;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitStopped = 3;

}  // namespace orthorl
