// Return estimators over one rollout of a vector env, with termination and truncation kept
// apart: GAE (PPO) and lambda-returns (PQN).
//
// T = rollout steps, N = envs; every (T, N) array is t-major: element (t, i) at t N + i.
// Step t of env i took s_t to s_{t+1} (the observation the step produced, VectorEnv::final_obs)
// with reward r_t. With v(s) the estimator's value of a state (V(s) for GAE, max_a Q(s, a) for
// lambda-returns), the value of s_{t+1} is
//   0                 where the step terminated (a terminal state of the MDP),
//   final_values(t,i) where it was truncated (a time limit: v of the ended episode's last
//                     observation, which the vector env has already replaced by a reset),
//   values(t+1, i)    otherwise (row T of values is v of the observation after the rollout).
// Call it v'_t. Both recursions stop at the end of an episode (done = terminated or truncated)
// and at the end of the rollout. A dropped step (MuJoCo's unstable simulation: its transition
// is none of the MDP's) is an episode end whose advantage is 0, so nothing of it reaches the
// steps before; gae only.
#pragma once

#include <cstdint>
#include <span>

namespace orthorl::rl {

struct RolloutValues {
  std::span<const float> rewards;       // (T, N)
  std::span<const float> values;        // (T + 1, N) v(s_t)
  std::span<const float> final_values;  // (T, N), read only where truncated
  std::span<const uint8_t> terminated;  // (T, N), 0/1
  std::span<const uint8_t> truncated;   // (T, N), 0/1
  std::span<const uint8_t> dropped = {};  // (T, N), 0/1, or empty: no step dropped
};

// Generalized advantage estimation (Schulman et al. 2016, eq. 11-16), into advantages (T, N):
//   delta_t = r_t + gamma v'_t - v(s_t)
//   A_t     = delta_t + gamma lambda (1 - done_t) A_{t+1},   A_T = 0;  A_t = 0 where dropped.
// The return target is A_t + v(s_t). Throws std::invalid_argument for arrays of other sizes.
void gae(const RolloutValues& in, int steps, int envs, double gamma, double lambda,
         std::span<float> advantages);

// Lambda-returns (Sutton and Barto 2018, eq. 12.18; Peng's Q(lambda) targets as PQN uses them),
// the textbook recursion, into returns (T, N):
//   G_t = r_t + gamma v'_t                                      where done_t or t = T - 1
//   G_t = r_t + gamma ((1 - lambda) v'_t + lambda G_{t+1})      otherwise.
// (purejaxql's pqn_minatar.py bootstraps the step t = T - 2 from v(s_T) instead of v(s_{T-1});
// this recursion does not.) Throws std::invalid_argument for arrays of other sizes.
void lambda_returns(const RolloutValues& in, int steps, int envs, double gamma, double lambda,
                    std::span<float> returns);

}  // namespace orthorl::rl
