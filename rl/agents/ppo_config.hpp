// PPO's own hyperparameters, each with the default of the paper's Table "MinAtar PPO
// hyperparameters" (Appendix A). Where the table is silent, CleanRL's ppo_atari.py chooses:
// advantage normalisation per minibatch, the clipped value loss, Adam eps 1e-5, and orthogonal
// init with gains sqrt(2) (conv and encoder), 0.01 (actor) and 1 (critic), biases zero.
// The run and network parts are rl/core/config.hpp's; together they are a PpoExperiment, whose
// defaults (ppo_defaults) are the preset minatar-ppo.
#pragma once

#include <cmath>
#include <nlohmann/json.hpp>

#include "rl/core/config.hpp"

namespace orthorl::rl {

struct PpoConfig {
  int num_steps = 128;            // rollout steps per env per iteration
  int update_epochs = 4;          // passes over each rollout
  int num_minibatches = 8;        // minibatches per pass (num_envs num_steps / this rows each)
  double gamma = 0.99;            // discount
  double gae_lambda = 0.95;       // GAE lambda
  double clip_coef = 0.2;         // ratio clip of the surrogate, and of the value (clip_vloss)
  double ent_coef = 0.01;         // entropy bonus
  double vf_coef = 0.5;           // value loss weight
  double max_grad_norm = 0.5;     // global-norm clip
  double lr = 5e-3;               // Adam learning rate
  bool anneal_lr = true;          // lr decays linearly to 0 over the iterations
  double adam_eps = 1e-5;         // CleanRL
  bool norm_adv = true;           // normalise advantages per minibatch (CleanRL)
  bool clip_vloss = true;         // clipped value loss (CleanRL)
  double encoder_gain = 1.4142135623730951;  // orthogonal init gain of conv and encoder, sqrt(2)
  double actor_gain = 0.01;       // of the actor head (CleanRL)
  double critic_gain = 1.0;       // of the critic head (CleanRL)
};

NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(PpoConfig, num_steps, update_epochs,
                                                num_minibatches, gamma, gae_lambda, clip_coef,
                                                ent_coef, vf_coef, max_grad_norm, lr, anneal_lr,
                                                adam_eps, norm_adv, clip_vloss, encoder_gain,
                                                actor_gain, critic_gain)

using PpoExperiment = ExperimentConfig<PpoConfig>;

// The table's run and network parts on MinAtar's default variant (sticky actions 0.1, the
// minimal action set: env_options empty): 64 envs, 10M steps, 128 test envs, 100 evaluations;
// conv 16 3x3, D = 256, orthogonal init.
PpoExperiment ppo_defaults(const std::string& env = "Breakout-MinAtar");

// Range checks of every part; InputError naming the key, its value and what is accepted.
void validate(const PpoExperiment& c);

}  // namespace orthorl::rl
