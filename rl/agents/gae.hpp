// Generalized advantage estimation (Schulman et al. 2016, eq. 11-16) over one rollout of a
// vector env, with termination and truncation kept apart.
//
// T = rollout steps, N = envs; every (T, N) array is t-major: element (t, i) at t N + i.
// Step t of env i took s_t to s_{t+1} (the observation the step produced, VectorEnv::final_obs)
// with reward r_t. The value of s_{t+1} is
//   0                 where the step terminated (a terminal state of the MDP),
//   final_values(t,i) where it was truncated (a time limit: V of the ended episode's last
//                     observation, which the vector env has already replaced by a reset),
//   values(t+1, i)    otherwise (row T of values is V of the observation after the rollout).
// Then
//   delta_t = r_t + gamma V(s_{t+1}) - V(s_t)
//   A_t     = delta_t + gamma lambda (1 - done_t) A_{t+1},   done = terminated or truncated,
// and A_T = 0: the recursion stops at the end of an episode and at the end of the rollout.
// The return target is A_t + V(s_t) (advantage plus the value it was measured against).
#pragma once

#include <cstdint>
#include <span>

namespace orthorl::rl {

struct GaeInputs {
  std::span<const float> rewards;       // (T, N)
  std::span<const float> values;        // (T + 1, N)
  std::span<const float> final_values;  // (T, N), read only where truncated
  std::span<const uint8_t> terminated;  // (T, N), 0/1
  std::span<const uint8_t> truncated;   // (T, N), 0/1
};

// Writes A (T, N) into advantages. Throws std::invalid_argument for arrays of other sizes.
void gae(const GaeInputs& in, int steps, int envs, double gamma, double lambda,
         std::span<float> advantages);

}  // namespace orthorl::rl
