// PPO (Schulman et al. 2017) with the clipped surrogate, as the paper's MinAtar table and
// CleanRL's ppo_atari.py run it, with the paper's bottleneck between the encoder and the two
// heads (rl/core/network.hpp: CNN encoder for images, OrthoProjection, actor k -> |A| and
// critic k -> 1 sharing h). One iteration: a rollout of num_steps in every training env
// (actions sampled from the policy), GAE (rl/agents/returns.hpp), then update_epochs passes of
// num_minibatches shuffled minibatches, each one gradient step. Evaluation takes the policy's
// mode (argmax of the logits); logging, checkpoints and resume are the run's (rl/core/run.hpp).
// A checkpoint falls between iterations, so no rollout is ever saved half-way.
//
// Box actions (MuJoCo): the same agent with a Gaussian policy, as the paper's Table "Brax MuJoCo
// (PPO) hyperparameters" and CleanRL's ppo_continuous_action.py run it. The actor head gives the
// means (R, A) and holds a state-independent log_std (1, A), initialised at log_std_init; a
// sample a = mean + e^log_std eps (eps ~ N(0, 1), one per element from the agent's stream) is
// stored unclipped with its log-probability, and the env gets a clipped to the Box's bounds.
// Evaluation takes the mean, clipped. With norm_obs every observation the policy acts on
// first merges into a running normaliser (rl/agents/obs_normalizer.hpp), then reaches the
// network normalised; the rollout stores it normalised, so the update sees what the policy saw;
// final and evaluation observations are normalised without merging. Rewards are multiplied by
// reward_scaling (Brax's constant scaling). A step on which the simulation went unstable
// (StepResult::unstable: truncated, the observation the one before the step) is dropped from
// GAE (rl/agents/returns.hpp), its advantage 0 and left out of the advantage normalisation, and
// counted.
//
// Differences from CleanRL, on purpose:
// - A truncated episode bootstraps from V of its final observation (rl/agents/returns.hpp);
//   CleanRL treats truncation as termination.
//
// Random streams of a run with seed s: Rng(s, kStreamInit) for weights, Rng(s,
// kStreamProjection) for B, Rng(s, kStreamAgent) for actions and minibatch shuffles, training
// env i from Rng(s, kStreamEnv + i).
//
// Metrics columns of its own: train_return_mean and train_episodes (training episodes finished
// since the previous row); pg_loss, value_loss, entropy, approx_kl ((ratio - 1) - log ratio) and
// clip_fraction (|ratio - 1| > clip_coef) as means over the minibatch updates since the previous
// row; lr (now). Box actions add unstable_steps (dropped steps since the previous row) and
// action_std (the mean of e^log_std, now).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "envs/vector_env.hpp"
#include "nn/optim.hpp"
#include "rl/agents/obs_normalizer.hpp"
#include "rl/agents/ppo_config.hpp"
#include "rl/core/agent.hpp"
#include "rl/core/network.hpp"
#include "rl/core/run.hpp"
#include "rl/core/train_episodes.hpp"

namespace orthorl::rl {

// One minibatch of a rollout. M = minibatch rows, O = observation size.
struct PpoBatch {
  Tensor obs;               // (M, O)
  std::vector<int> action;  // (M) Discrete actions
  Tensor box_action;        // (M, A) Box actions: the unclipped samples
  Tensor logprob;           // (M, 1) log pi_old(a | s)
  Tensor advantage;         // (M, 1) as the loss uses it (normalised when norm_adv)
  Tensor value;             // (M, 1) V_old(s)
  Tensor ret;               // (M, 1) return target A + V_old
};

// The clipped PPO objective on logits (M, A) and values (M, 1) of a minibatch:
//   ratio   = exp(log pi(a|s) - log pi_old(a|s))
//   pg      = mean max(-A ratio, -A clip(ratio, 1 - c, 1 + c))                (eq. 7)
//   value   = 0.5 mean max((V - R)^2, (V_old + clip(V - V_old, -c, c) - R)^2)  (clip_vloss)
//             or 0.5 mean (V - R)^2
//   entropy = mean_rows -sum_a pi log pi
//   loss    = pg - ent_coef entropy + vf_coef value                            (eq. 9)
// The batch's tensors are leaves without gradient; they must outlive the tape's use.
struct PpoLoss {
  Var loss, pg, value, entropy, log_ratio;  // log_ratio (M, 1)
};
template <typename T>
PpoLoss ppo_loss(Tape<T>& t, Var logits, Var values, const TensorT<T>& old_logprob,
                 const TensorT<T>& advantage, const TensorT<T>& old_value, const TensorT<T>& ret,
                 std::span<const int> action, const PpoConfig& c);

// The same objective for a Gaussian policy N(mean, diag(e^{2 log_std})) over Box actions: the
// log-probabilities of the unclipped samples action (M, A), and its entropy (the same for every
// row), from means (M, A) and log_std (1, A).
template <typename T>
PpoLoss ppo_loss(Tape<T>& t, Var mean, Var log_std, Var values, const TensorT<T>& old_logprob,
                 const TensorT<T>& advantage, const TensorT<T>& old_value, const TensorT<T>& ret,
                 const TensorT<T>& action, const PpoConfig& c);

class PpoAgent : public Agent {
 public:
  PpoAgent(const PpoExperiment& c, uint64_t seed);
  PpoAgent(const PpoAgent&) = delete;  // the parameter list points into its own network
  PpoAgent& operator=(const PpoAgent&) = delete;

  void start(uint64_t seed) override;
  void iterate() override;
  int64_t env_steps() const override { return env_steps_; }
  void evaluation_policy(const Tensor& obs, PolicyStep& out) override;
  void log(MetricsRow& row) override;
  void archive(Archive& ar) override;

  // One gradient step on a minibatch: forward, clipped losses, backward, clipping, Adam.
  // Returns the loss before the step. What iterate() calls, and what benchmarks time.
  double update(const PpoBatch& batch);

  int64_t minibatch_rows() const { return rows_ / c_.algo.num_minibatches; }
  int obs_size() const { return obs_size_; }
  int num_actions() const { return num_actions_; }  // |A| logits, or the Box's A means
  bool continuous() const { return continuous_; }   // a Box action space: the Gaussian policy
  envs::VectorEnv& training_envs() { return envs_; }  // for tests and tools

 private:
  void rollout();
  void observe(std::span<const float> obs, bool merge);
  void advantages();
  void gather_minibatch(std::span<const int> rows);
  // The network on observations (R, O): logits (R, A) or the Gaussian's means (R, A) and its
  // log_std (1, A), values (R, 1) and the features.
  struct Outputs {
    BottleneckNet::Features features;
    Var logits, values, log_std;
  };
  Outputs policy(Tape<float>& t, const Tensor& obs);
  void sample_actions(const Outputs& out, int64_t row0);

  const PpoExperiment c_;
  envs::VectorEnv envs_;
  const bool continuous_;
  const int obs_size_, num_actions_;
  std::vector<float> action_low_, action_high_;  // (A) Box bounds
  const int64_t rows_;         // T N, one rollout
  const int64_t iterations_;   // of the whole run, for the lr schedule
  Rng rng_;
  BottleneckNet net_;
  std::vector<nn::Param*> params_;
  nn::Adam adam_;

  // The rollout, t-major (row t N + i is step t of env i); reused, so a steady-state iteration
  // allocates nothing.
  Tensor obs_;                          // (T N, O)
  std::vector<int> actions_;            // (T N)
  Tensor box_actions_;                  // (T N, A) unclipped samples
  std::vector<float> logprobs_, values_, rewards_, final_values_, advantages_;
  std::vector<uint8_t> terminated_, truncated_, dropped_;
  Tape<float> tape_, act_tape_, eval_tape_;
  Tensor step_obs_, truncated_obs_, step_sample_, eval_obs_;
  std::vector<float> step_box_;  // (N A) the clipped actions the envs get
  ObsNormalizer obs_norm_;
  std::vector<int> truncated_rows_, order_;
  std::vector<double> probs_;
  PpoBatch batch_;

  // Counters, and the accumulators of the current metrics row.
  int64_t env_steps_ = 0, iteration_ = 0;
  TrainEpisodes train_episodes_;
  double pg_sum_ = 0, value_sum_ = 0, entropy_sum_ = 0, kl_sum_ = 0, clip_sum_ = 0;
  int64_t updates_ = 0, unstable_steps_ = 0;
};

// A PPO run: validates the config, prepares the run directory and trains (rl/core/run.hpp).
TrainResult train_ppo(const PpoExperiment& config, uint64_t seed, const TrainOptions& options);

// The PPO agent of a run directory, read back from its checkpoint (rl/core/run.hpp).
SavedAgent restore_ppo(const PpoExperiment& config, uint64_t seed, const std::string& run_dir);

}  // namespace orthorl::rl
