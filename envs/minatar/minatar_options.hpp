// The options of the MinAtar family, as a struct the games take and as the env options
// (env_options.hpp) people pass:
//   sticky_action_prob=P       probability of repeating the previous executed action, default 0.1
//   actions=minimal|full       the game's minimal action set (default) or all six
//   difficulty_ramping=on|off  speed-up over time in the games that ramp, default on
//   max_episode_steps=N        truncate episodes after N steps, default 0 (no cap)
#pragma once

#include <string>

#include "envs/env_options.hpp"

namespace orthorl::envs {

struct MinAtarOptions {
  double sticky_action_prob = 0.1;  // probability of repeating the previous executed action
  bool minimal_action_set = true;   // the game's minimal set; false: all six actions
  bool difficulty_ramping = true;   // games with ramping speed up over time
  int max_episode_steps = 0;        // truncation cap; 0 means none
};

// The MinAtar options of env `id` from its env options, defaults filled in. A key outside the
// four above or a bad value throws InputError naming it and what is accepted.
MinAtarOptions minatar_options(const std::string& id, const EnvOptions& options);

}  // namespace orthorl::envs
