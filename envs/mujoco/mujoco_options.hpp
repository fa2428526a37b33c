// The options every MuJoCo task takes, as a struct MujocoEnv::set_options takes and as the env
// options (env_options.hpp) people pass:
//   action_repeat=N      each action applied N times per step (N >= 1, default 1): the rewards
//                        and reward terms summed, stopping at the end of the episode
//   max_episode_steps=N  the time limit in the task's own steps (N >= 1; default the task's,
//                        Gymnasium's TimeLimit), counted in every repeat, as Brax's
//                        episode_length is: action_repeat=4 max_episode_steps=1000 gives
//                        episodes of 250 steps of 4 repeats
#pragma once

#include <string>

#include "envs/env_options.hpp"

namespace orthorl::envs {

struct MujocoOptions {
  int action_repeat = 1;      // times each action is applied per step
  int max_episode_steps = 0;  // the time limit in the task's steps; 0: the task's own
};

// The MuJoCo options of env `id` from its env options, defaults filled in. A key outside the two
// above or a bad value throws InputError naming it and what is accepted.
MujocoOptions mujoco_options(const std::string& id, const EnvOptions& options);

}  // namespace orthorl::envs
