// The registry: every environment by its id, made with the options people pass on the command
// line and in configs.
//
//   make("CartPole-v1"), make("Breakout-MinAtar", EnvOptions::parse({"actions=full"}))
//
// Options are key=value strings (env_options.hpp) that each family checks itself:
//   classic control (CartPole-v1, Acrobot-v1, Pendulum-v1): none; each env's time limit (500,
//     500 and 200 steps) is part of the env, as in Gymnasium's registration.
//   MuJoCo (HalfCheetah-v4, Hopper-v4, Walker2d-v4, Reacher-v4): action_repeat,
//     max_episode_steps (mujoco/mujoco_options.hpp); the default time limit (1000 steps,
//     Reacher's 50) is part of the env. Copies share one compiled model (mujoco/mujoco_model.hpp).
//   MinAtar (the five *-MinAtar games): sticky_action_prob, actions, difficulty_ramping,
//     max_episode_steps (minatar/minatar_options.hpp).
// A key the family does not accept, or a bad value, throws InputError naming it and the keys
// accepted.
#pragma once

#include <string>
#include <vector>

#include "envs/env.hpp"
#include "envs/env_options.hpp"

namespace orthorl::envs {

// A new env by id; an unknown id throws InputError listing the known ones.
EnvPtr make(const std::string& id, const EnvOptions& options = {});

// The registered ids in table order.
std::vector<std::string> registered_ids();

}  // namespace orthorl::envs
