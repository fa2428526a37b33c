// The step-by-step trace behind `orthorl env trace`: reset, optionally set the internal state,
// apply actions until the episode ends, one JSON object per row:
//   {"t": 0, "state": [...], "obs": [...], "reward": 0.0, "terminated": false, "truncated": false}
// Row t = 0 is what reset(seed) gives, as Gymnasium's reset(seed) returns it (reward 0, no
// flags); a given internal state replaces the reset's state after that row, as
// `env.unwrapped.state = s` does in Gymnasium. Row t >= 1 is the result of step(actions[t - 1])
// (row t - 1 of the reference files in tests/data). state is the internal state after the reset
// or the step ([] for envs that do not expose it); obs is the float32 observation widened to
// double. A MuJoCo task's rows also hold "qpos", "qvel", "info" (each reward term and extra of
// the step by Gymnasium's info name; empty for the reset) and "unstable" (the simulation reset
// itself: see MujocoEnv). Floats are written with 17 significant digits (they round-trip
// exactly; a non-finite value would be written as null).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "envs/env.hpp"

namespace orthorl::envs {

struct TraceStep {
  int t = 0;                  // 0: the reset; t >= 1: after step(actions[t - 1])
  std::vector<double> state;  // internal state after the reset or step, empty if not exposed
  std::vector<float> obs;     // observation after the reset or step
  StepResult result;          // the step's (all zero and false for the reset)
  // MuJoCo tasks only (empty otherwise): the simulation's state and the step's info.
  std::vector<double> qpos, qvel;
  std::vector<std::pair<std::string, double>> info;
};

// reset(seed) as row 0; set_state(state) unless state is empty; then step through actions, one
// row each, stopping at the end of the episode. Every action is checked against the action space
// before any step; one it refuses throws InputError (the actions are the user's), as does a
// state that set_state refuses.
std::vector<TraceStep> trace(Env& env, std::span<const double> state, std::span<const int> actions,
                             uint64_t seed = 0);
// The same for a Box action space: one action of action_space().numel() floats after another.
// Their count and finiteness are checked before any step, their bounds by the env (Pendulum
// clips).
std::vector<TraceStep> trace(Env& env, std::span<const double> state,
                             std::span<const float> actions, uint64_t seed = 0);

// One step as a single-line JSON object (no trailing newline).
std::string to_json(const TraceStep& step);

}  // namespace orthorl::envs
