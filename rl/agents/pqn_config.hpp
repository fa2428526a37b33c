// PQN's own hyperparameters, each with the default of purejaxql's MinAtar config
// (purejaxql/config/alg/pqn_minatar.yaml, as ../shared/REFERENCES.md section 2.3 records it):
// 128 envs x 32 steps, lambda-returns with lambda 0.65, 2 epochs of 32 minibatches, RAdam
// (optax's defaults: b1 0.9, b2 0.999, eps 1e-8, threshold 5) with lr 5e-4 decayed linearly over
// the gradient steps, global-norm clip 10, epsilon 1 -> 0.05 over the first tenth of the
// iterations. The network is pqn_minatar.py's: conv 16 3x3, LayerNorm, ReLU, Dense(128),
// LayerNorm, ReLU (that output is z), then the bottleneck and the Q head; he_normal conv and
// dense weights (lecun_normal with gain sqrt 2), the head's lecun_normal (Flax's default).
// The run and network parts are rl/core/config.hpp's; together they are a PqnExperiment, whose
// defaults (pqn_defaults) are the preset minatar-pqn.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "rl/core/config.hpp"

namespace orthorl::rl {

struct PqnConfig {
  int num_steps = 32;
  int num_epochs = 2;
  int num_minibatches = 32;
  double gamma = 0.99;
  double lambda = 0.65;
  double lr = 5e-4;
  bool lr_linear_decay = true;
  double max_grad_norm = 10;
  double epsilon_start = 1.0;
  double epsilon_finish = 0.05;
  double epsilon_decay = 0.1;
  double encoder_gain = 1.4142135623730951;  // sqrt(2): he_normal from lecun_normal
};

// Every key with one line on what it means and where its default comes from
// (rl/core/config.hpp).
template <typename C, typename F>
requires std::same_as<std::remove_const_t<C>, PqnConfig>
void for_each_key(C& c, F&& f) {
  using enum KeySource;
  f("num_steps", c.num_steps, "rollout steps per env per iteration", kPurejaxql);
  f("num_epochs", c.num_epochs, "passes over each rollout", kPurejaxql);
  f("num_minibatches", c.num_minibatches,
    "minibatches per pass (num_envs num_steps / this rows each)", kPurejaxql);
  f("gamma", c.gamma, "discount", kPurejaxql);
  f("lambda", c.lambda, "lambda of the lambda-return targets (textbook recursion)", kPurejaxql);
  f("lr", c.lr, "RAdam learning rate", kPurejaxql);
  f("lr_linear_decay", c.lr_linear_decay,
    "decay lr linearly to 1e-20 over the run's gradient steps", kPurejaxql);
  f("max_grad_norm", c.max_grad_norm, "global-norm gradient clip (0 = off)", kPurejaxql);
  f("epsilon_start", c.epsilon_start, "exploration epsilon at the first iteration", kPurejaxql);
  f("epsilon_finish", c.epsilon_finish, "epsilon after the decay", kPurejaxql);
  f("epsilon_decay", c.epsilon_decay,
    "fraction of the iterations over which epsilon decays linearly", kPurejaxql);
  f("encoder_gain", c.encoder_gain,
    "init gain of the conv and the encoder on lecun_normal (sqrt 2: he_normal)", kPurejaxql);
}
inline void to_json(nlohmann::json& j, const PqnConfig& c) { keys_to_json(j, c); }
inline void from_json(const nlohmann::json& j, PqnConfig& c) { keys_from_json(j, c); }

using PqnExperiment = ExperimentConfig<PqnConfig>;

// purejaxql's run and network parts on MinAtar's default variant (sticky actions 0.1, the
// minimal action set: env_options empty), with the paper's evaluation protocol: 128 envs, 10M
// steps, 128 test envs, 100 evaluations; conv 16 3x3, D = 128, LayerNorms, lecun_normal.
PqnExperiment pqn_defaults(const std::string& env = "Breakout-MinAtar");

// Range checks of every part; InputError naming the key, its value and what is accepted.
void validate(const PqnExperiment& c);
// What makes the run other than asked (one sentence each; empty if nothing): a budget below
// one rollout still collects one whole rollout.
std::vector<std::string> learning_warnings(const PqnExperiment& c);

}  // namespace orthorl::rl
