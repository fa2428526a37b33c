// check_env: Gymnasium-style checks of any Env (in the spirit of gymnasium/utils/env_checker.py,
// ECOSYSTEM.md A4), shared by the env tests and `orthorl env check`.
//
// The checks, each one named result:
//   "the spaces are well formed"                    actions Discrete(n > 0) or a bounded float32
//                                                   Box; observations a sane float32/bool Box
//   "the same seed gives the same trajectory"       reset(seed) + random steps, twice, same bytes
//   "different seeds give different trajectories"   reset(seed) vs reset(seed + 1)
//   "observations stay inside the observation space" over opt.random_steps random steps
//   "actions outside the action space are refused"  Discrete: step(-1) and step(n); Box: a NaN,
//                                                   one float too many and an index; each throws
//                                                   invalid_argument (a Box action outside the
//                                                   bounds is the env's to refuse or clip)
//   "a step after the end of an episode is refused" step() of an ended episode throws logic_error
//   "the state round-trips and bad states are refused" (skipped, with the reason, when the env
//                                                   does not expose state(): MinAtar's games)
//   "render gives a picture"                        non-empty after reset and after a step
// Episodes that end during a check are reset without a seed. Before each seeded run the env is
// primed with a fixed action (index 0, or a Box's lower bounds) for a few steps, so that state an
// env keeps across reset() (MinAtar's last executed action) is the same at the start of both runs
// being compared. Random actions come from Rng(opt.seed, Rng::kStreamAgent), drawn by
// Space::sample (uniform within a Box's bounds). The env is left in an arbitrary state: reset it
// before further use.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "envs/env.hpp"

namespace orthorl::envs {

struct CheckResult {
  std::string name;    // the property checked, as a sentence
  bool ok = false;       // whether it holds (true for a skipped check: nothing failed)
  std::string detail;    // what was checked, the first failure found, or why it was skipped
  bool skipped = false;  // the env lacks what the check needs, so nothing was checked
};

struct CheckOptions {
  uint64_t seed = 123;             // seeds the env's runs and the random actions
  int trajectory_steps = 300;      // steps compared by the two seed checks
  int random_steps = 5000;         // random steps checked against the observation space
  int max_steps_to_end = 200'000;  // random steps allowed for an episode to end
};

std::vector<CheckResult> check_env(Env& env, const CheckOptions& opt = {});

// True when every result is ok.
bool all_ok(std::span<const CheckResult> results);

}  // namespace orthorl::envs
