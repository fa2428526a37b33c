// DQN (Mnih et al. 2015) as purejaxrl's dqn.py runs it, with the paper's bottleneck between the
// encoder and the Q head (rl/core/network.hpp). One iteration: act epsilon-greedily in every
// training env, store the transitions, learn (TD targets from the target network, loss, Adam),
// sync the target. Evaluation, logging, checkpoints and resume are the run's (rl/core/run.hpp).
//
// Differences from purejaxrl, on purpose:
// - Transitions store the step's own next observation (the final one when an episode ended),
//   and only `terminated` stops bootstrapping: a time limit bootstraps from the final
//   observation (purejaxrl treats truncation as termination).
// - Evaluation is greedy on the run's test envs (rl/core/evaluator.hpp).
//
// Random streams of a run with seed s: Rng(s, kStreamInit) for weights, Rng(s,
// kStreamProjection) for B, Rng(s, kStreamAgent) for exploration and minibatches, training env
// i from Rng(s, kStreamEnv + i) (envs/vector_env.hpp).
//
// Metrics columns of its own: train_return_mean and train_episodes (training episodes finished
// since the previous row), td_loss and q_mean (means over the updates since the previous row:
// the loss and Q(s, a) of the sampled batches), epsilon (now).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "envs/vector_env.hpp"
#include "nn/optim.hpp"
#include "rl/agents/dqn_config.hpp"
#include "rl/agents/replay_buffer.hpp"
#include "rl/core/agent.hpp"
#include "rl/core/network.hpp"
#include "rl/core/run.hpp"
#include "rl/core/train_episodes.hpp"

namespace orthorl::rl {

class DqnAgent : public Agent {
 public:
  DqnAgent(const DqnExperiment& c, uint64_t seed);
  DqnAgent(const DqnAgent&) = delete;  // the parameter lists point into its own networks
  DqnAgent& operator=(const DqnAgent&) = delete;

  void start(uint64_t seed) override;
  void iterate() override;
  int64_t env_steps() const override { return env_steps_; }
  void evaluation_policy(const Tensor& obs, PolicyStep& out) override;
  void log(MetricsRow& row) override;
  void archive(Archive& ar) override;

  // One gradient step on a minibatch: targets, loss, backward, clipping, Adam. Returns the
  // loss before the step. What iterate() calls after sampling, and what bench_dqn_step times.
  double update(const ReplayBuffer::Batch& batch);

  const ReplayBuffer& buffer() const { return buffer_; }

 private:
  void act_and_store();
  void learn();

  const DqnExperiment c_;
  envs::VectorEnv envs_;
  const int obs_size_, num_actions_;
  Rng rng_;
  BottleneckNet online_, target_;
  std::vector<nn::Param*> online_params_, target_params_;
  nn::Adam adam_;
  ReplayBuffer buffer_;
  const int64_t learning_starts_;  // env steps (schedule(c))
  nn::LinearSchedule epsilon_;

  // Reused buffers: a steady-state iteration allocates nothing.
  Tape<float> tape_, act_tape_, eval_tape_;
  ReplayBuffer::Batch batch_;
  Tensor obs_tensor_, y_;
  std::vector<float> obs_prev_;
  std::vector<int> actions_, greedy_;

  // Counters, and the accumulators of the current metrics row.
  int64_t env_steps_ = 0;
  TrainEpisodes train_episodes_;
  double loss_sum_ = 0, q_sum_ = 0;
  int64_t updates_ = 0;
};

// A DQN run: validates the config, prepares the run directory and trains (rl/core/run.hpp).
TrainResult train_dqn(const DqnExperiment& config, uint64_t seed, const TrainOptions& options);

// The DQN agent of a run directory, read back from its checkpoint (rl/core/run.hpp).
SavedAgent restore_dqn(const DqnExperiment& config, uint64_t seed, const std::string& run_dir);

// The TD target y = r + gamma (1 - terminated) max_a' Q_target(s', a') for each row.
// Shapes: reward, not_terminated (B, 1); q_next (B, A); out (B, 1).
void td_targets(const Tensor& reward, const Tensor& not_terminated, const Tensor& q_next,
                double gamma, Tensor& out);

// Stores the N transitions of one vector step: (obs_before[i], actions[i], reward, s', terminated)
// with s' = final_obs()[i], the observation the step produced (the ended episode's last one).
void store_step(ReplayBuffer& buffer, std::span<const float> obs_before,
                std::span<const int> actions, const envs::VectorEnv& envs);

}  // namespace orthorl::rl
