// The step-by-step trace behind `orthorl env trace`: reset, optionally set the internal state,
// apply actions until the episode ends, one JSON object per step:
//   {"t": 0, "state": [...], "obs": [...], "reward": 1.0, "terminated": false, "truncated": false}
// t is the index of the action applied (row t of the reference files in tests/data); state is
// the internal state after the step ([] for envs that do not expose it); obs is the float32
// observation widened to double. Floats are written with 17 significant digits (they round-trip
// exactly; a non-finite value would be written as null).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "envs/env.hpp"

namespace orthorl::envs {

struct TraceStep {
  int t = 0;                  // index of the action applied
  std::vector<double> state;  // internal state after the step, empty if not exposed
  std::vector<float> obs;     // observation after the step
  StepResult result;
};

// reset(seed); set_state(state) unless state is empty; then step through actions, stopping at
// the end of the episode. Every action is checked against the action space before any step; one
// it refuses throws InputError (the actions are the user's).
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
