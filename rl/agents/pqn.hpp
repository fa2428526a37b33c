// PQN (Gallici et al. 2025, "Simplifying Deep Temporal Difference Learning") as purejaxql's
// pqn_minatar.py runs it, with the paper's bottleneck between the encoder and the Q head
// (rl/core/network.hpp with encoder_layer_norm: conv, LayerNorm, ReLU, Dense, LayerNorm, ReLU =
// z, then h = B^T z, then Linear(k, |A|)). No replay buffer and no target network. One
// iteration: a rollout of num_steps in every training env, epsilon-greedy on the current
// network (each env draws its own uniform and its own random action); lambda-returns over the
// rollout from max_a Q of the states seen (rl/agents/returns.hpp); then num_epochs passes of
// num_minibatches shuffled minibatches, each one gradient step on 0.5 mean (Q(s, a) - G)^2,
// global-norm clipped, RAdam. Evaluation is greedy; logging, checkpoints and resume are the
// run's (rl/core/run.hpp). A checkpoint falls between iterations.
//
// Differences from purejaxql, on purpose:
// - The lambda-returns are the textbook recursion: step T - 2 bootstraps from max Q(s_{T-1});
//   purejaxql's reverse scan uses max Q(s_T) there (../shared/REFERENCES.md section 2.3).
// - A truncated episode bootstraps from max Q of its final observation; purejaxql (gymnax's
//   done) treats truncation as termination. MinAtar's default variant has no time limit.
// - The env is MinAtar's own default variant (sticky actions 0.1), not gymnax's (none), and
//   observations enter as MinAtar's 0/1 planes: pqn_minatar.py divides them by 255 as if they
//   were bytes, which the LayerNorm after the conv mostly cancels.
//
// Random streams of a run with seed s: Rng(s, kStreamInit) for weights, Rng(s,
// kStreamProjection) for B, Rng(s, kStreamAgent) for exploration and minibatch shuffles, training
// env i from Rng(s, kStreamEnv + i).
//
// Metrics columns of its own: train_return_mean and train_episodes (training episodes finished
// since the previous row), td_loss and q_mean (means over the gradient steps since the previous
// row: the loss and Q(s, a) of the minibatches), epsilon and lr (now).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "envs/vector_env.hpp"
#include "nn/optim.hpp"
#include "rl/agents/pqn_config.hpp"
#include "rl/core/agent.hpp"
#include "rl/core/network.hpp"
#include "rl/core/run.hpp"
#include "rl/core/train_episodes.hpp"

namespace orthorl::rl {

class PqnAgent : public Agent {
 public:
  PqnAgent(const PqnExperiment& c, uint64_t seed);
  PqnAgent(const PqnAgent&) = delete;  // the parameter list points into its own network
  PqnAgent& operator=(const PqnAgent&) = delete;

  void start(uint64_t seed) override;
  void iterate() override;
  int64_t env_steps() const override { return env_steps_; }
  void evaluation_policy(const Tensor& obs, PolicyStep& out) override;
  void log(MetricsRow& row) override;
  void archive(Archive& ar) override;

  // One gradient step on the rollout's rows `rows`: forward, loss against their lambda-returns,
  // backward, clipping, RAdam. Returns the loss before the step.
  double update(std::span<const int> rows);

  // epsilon and the learning rate now.
  double epsilon() const;
  double learning_rate() const;

 private:
  void rollout();
  // max_a Q(s, a) of observations (R, O) into out (R), the greedy actions into greedy_.
  void max_q(const Tensor& obs, std::span<float> out);

  const PqnExperiment c_;
  envs::VectorEnv envs_;
  const int obs_size_, num_actions_;
  const int64_t rows_;        // T N, one rollout
  const int64_t iterations_;  // of the whole run, for the epsilon schedule
  Rng rng_;
  BottleneckNet net_;
  std::vector<nn::Param*> params_;
  nn::Adam radam_;
  const nn::LinearSchedule epsilon_, lr_;

  // The rollout, t-major (row t N + i is step t of env i); reused, so a steady-state iteration
  // allocates nothing.
  Tensor obs_;                                                  // (T N, O)
  std::vector<int> actions_, greedy_;                           // (T N), (N)
  std::vector<float> max_q_, rewards_, final_max_q_, returns_;  // (T + 1) N, then (T N) each
  std::vector<uint8_t> terminated_, truncated_;
  Tape<float> tape_, act_tape_, eval_tape_;
  Tensor step_obs_, truncated_obs_, batch_obs_, batch_returns_;
  std::vector<int> truncated_rows_, order_, batch_actions_;
  std::vector<float> truncated_max_q_;

  // Counters, and the accumulators of the current metrics row.
  int64_t env_steps_ = 0, iteration_ = 0;
  TrainEpisodes train_episodes_;
  double loss_sum_ = 0, q_sum_ = 0;
  int64_t updates_ = 0;
};

// A PQN run: validates the config, prepares the run directory and trains (rl/core/run.hpp).
TrainResult train_pqn(const PqnExperiment& config, uint64_t seed, const TrainOptions& options);

// The PQN agent of a run directory, read back from its checkpoint (rl/core/run.hpp).
SavedAgent restore_pqn(const PqnExperiment& config, uint64_t seed, const std::string& run_dir);

}  // namespace orthorl::rl
