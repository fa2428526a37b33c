// PPO's own hyperparameters, each with the default of the paper's Table "MinAtar PPO
// hyperparameters" (Appendix A). Where the table is silent, CleanRL's ppo_atari.py chooses:
// advantage normalisation per minibatch, the clipped value loss, Adam eps 1e-5, and orthogonal
// init with gains sqrt(2) (conv and encoder), 0.01 (actor) and 1 (critic), biases zero.
// The keys of continuous control (norm_obs, obs_clip, reward_scaling, log_std_init) default to
// what leaves a discrete run as it was; the MuJoCo presets set them from the paper's Table
// "Brax MuJoCo (PPO) hyperparameters" (rl/experiments/presets.cpp).
// The run and network parts are rl/core/config.hpp's; together they are a PpoExperiment, whose
// defaults (ppo_defaults) are the preset minatar-ppo.
#pragma once

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "rl/core/config.hpp"

namespace orthorl::rl {

struct PpoConfig {
  int num_steps = 128;
  int update_epochs = 4;
  int num_minibatches = 8;
  double gamma = 0.99;
  double gae_lambda = 0.95;
  double clip_coef = 0.2;
  double ent_coef = 0.01;
  double vf_coef = 0.5;
  double max_grad_norm = 0.5;
  double lr = 5e-3;
  bool anneal_lr = true;
  double adam_eps = 1e-5;
  bool norm_adv = true;
  bool clip_vloss = true;
  double encoder_gain = 1.4142135623730951;  // sqrt(2)
  double actor_gain = 0.01;
  double critic_gain = 1.0;
  bool norm_obs = false;
  double obs_clip = 10.0;
  double reward_scaling = 1.0;
  double log_std_init = 0.0;
};

// Every key with one line on what it means and where its default comes from
// (rl/core/config.hpp).
template <typename C, typename F>
  requires std::same_as<std::remove_const_t<C>, PpoConfig>
void for_each_key(C& c, F&& f) {
  using enum KeySource;
  f("num_steps", c.num_steps, "rollout steps per env per iteration", kPaper);
  f("update_epochs", c.update_epochs, "passes over each rollout", kPaper);
  f("num_minibatches", c.num_minibatches,
    "minibatches per pass (num_envs num_steps / this rows each)", kPaper);
  f("gamma", c.gamma, "discount", kPaper);
  f("gae_lambda", c.gae_lambda, "GAE lambda", kPaper);
  f("clip_coef", c.clip_coef, "ratio clip of the surrogate, and of the value (clip_vloss)",
    kPaper);
  f("ent_coef", c.ent_coef, "entropy bonus", kPaper);
  f("vf_coef", c.vf_coef, "value loss weight", kPaper);
  f("max_grad_norm", c.max_grad_norm, "global-norm gradient clip (0 = off)", kPaper);
  f("lr", c.lr, "Adam learning rate", kPaper);
  f("anneal_lr", c.anneal_lr, "decay lr linearly to 0 over the iterations", kPaper);
  f("adam_eps", c.adam_eps, "Adam epsilon", kCleanRL);
  f("norm_adv", c.norm_adv, "normalise advantages per minibatch", kCleanRL);
  f("clip_vloss", c.clip_vloss, "clipped value loss", kCleanRL);
  f("encoder_gain", c.encoder_gain, "orthogonal init gain of the conv and the encoder (sqrt 2)",
    kCleanRL);
  f("actor_gain", c.actor_gain, "orthogonal init gain of the actor head", kCleanRL);
  f("critic_gain", c.critic_gain, "orthogonal init gain of the critic head", kCleanRL);
  f("norm_obs", c.norm_obs,
    "running observation normalisation (rl/agents/obs_normalizer.hpp; on in the MuJoCo "
    "presets, as the paper's table), checkpointed", kOurs);
  f("obs_clip", c.obs_clip, "normalised observations are clipped to [-this, this]", kCleanRL);
  f("reward_scaling", c.reward_scaling, "rewards are multiplied by this before GAE", kPaper);
  f("log_std_init", c.log_std_init,
    "Box actions: the Gaussian policy's state-independent log-std starts here", kPaper);
}
inline void to_json(nlohmann::json& j, const PpoConfig& c) { keys_to_json(j, c); }
inline void from_json(const nlohmann::json& j, PpoConfig& c) { keys_from_json(j, c); }

using PpoExperiment = ExperimentConfig<PpoConfig>;

// The table's run and network parts on MinAtar's default variant (sticky actions 0.1, the
// minimal action set: env_options empty): 64 envs, 10M steps, 128 test envs, 100 evaluations;
// conv 16 3x3, D = 256, orthogonal init.
PpoExperiment ppo_defaults(const std::string& env = "Breakout-MinAtar");

// The paper's Table "Brax MuJoCo (PPO) hyperparameters", HalfCheetah's column, for a MuJoCo task
// (HalfCheetah-v4, Hopper-v4, Walker2d-v4), scaled to a 2-core CPU; the values and why in
// ppo_config.cpp.
PpoExperiment ppo_mujoco_defaults(const std::string& env = "HalfCheetah-v4");
// The same table's Reacher column for Reacher-v4 (Gymnasium's 50-step episodes), scaled alike.
PpoExperiment ppo_reacher_defaults();

// The same table's Humanoid column for Humanoid-v4, scaled as ppo_mujoco_defaults; the values
// and why in ppo_config.cpp.
PpoExperiment ppo_humanoid_defaults();

// The same table's Pusher column for Pusher-v4, scaled as ppo_mujoco_defaults; ppo_config.cpp.
PpoExperiment ppo_pusher_defaults();

// Range checks of every part; InputError naming the key, its value and what is accepted.
void validate(const PpoExperiment& c);
// What makes the run other than asked (one sentence each; empty if nothing): a budget below
// one rollout still collects one whole rollout.
std::vector<std::string> learning_warnings(const PpoExperiment& c);

}  // namespace orthorl::rl
