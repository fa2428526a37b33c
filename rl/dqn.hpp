// DQN (Mnih et al. 2015) as purejaxrl's dqn.py runs it, with the paper's bottleneck between the
// encoder and the Q head. The train loop reads top to bottom: act, store, learn (targets, loss,
// update), sync the target, evaluate and log, checkpoint.
//
// Differences from purejaxrl, on purpose:
// - Transitions store the step's own next observation (the final one when an episode ended),
//   and only `terminated` stops bootstrapping: a time limit bootstraps from the final
//   observation (purejaxrl treats truncation as termination).
// - Evaluation runs `test_envs` greedy episodes in parallel, `num_evals` times, with seeds that
//   depend on the evaluation index only, so every training seed is scored on the same episodes.
//
// Random streams of a run with seed s: Rng(s, kStreamInit) for weights, Rng(s,
// kStreamProjection) for B, Rng(s, kStreamAgent) for exploration and minibatches, training env
// i from Rng(s, kStreamEnv + i) (envs/vector_env.hpp); evaluation e resets with seed
// kEvalSeed + e whatever s is.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "envs/vector_env.hpp"
#include "rl/dqn_config.hpp"
#include "rl/replay_buffer.hpp"

namespace orthorl::rl {

struct TrainOptions {
  std::string out_dir;           // run directory; empty: write nothing
  bool resume = false;           // continue from out_dir/checkpoint/state.ckpt
  bool progress = false;         // a progress line on stderr (the CLI sets it for terminals)
  int64_t stop_at_steps = 0;     // tests: checkpoint and stop as a signal would, at this step
};

struct TrainResult {
  std::string status;            // "finished" or "interrupted"
  int64_t env_steps = 0;
  double final_eval_return = 0;  // mean greedy return of the last evaluation
  double wall_seconds = 0;
  std::vector<std::vector<double>> metrics;  // rows in kMetricsColumns order
};

inline constexpr uint64_t kEvalSeed = 1'000'000'007;

TrainResult train_dqn(const DqnConfig& config, uint64_t seed, const TrainOptions& options);

// The TD target y = r + gamma (1 - terminated) max_a' Q_target(s', a') for each row.
// Shapes: reward, not_terminated (B, 1); q_next (B, A); out (B, 1).
void td_targets(const Tensor& reward, const Tensor& not_terminated, const Tensor& q_next,
                double gamma, Tensor& out);

// Stores the N transitions of one vector step: (obs_before[i], actions[i], reward, s', terminated)
// with s' = final_obs()[i], the observation the step produced (the ended episode's last one).
void store_step(ReplayBuffer& buffer, std::span<const float> obs_before,
                std::span<const int> actions, const envs::VectorEnv& envs);

}  // namespace orthorl::rl
