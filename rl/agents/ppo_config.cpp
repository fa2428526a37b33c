#include "rl/agents/ppo_config.hpp"

#include <string>

#include "rl/core/run_writer.hpp"

namespace orthorl::rl {

PpoExperiment ppo_defaults(const std::string& env) {
  PpoExperiment c;
  c.run.env = env;
  c.run.total_timesteps = 10'000'000;
  c.run.num_envs = 64;
  c.run.test_envs = 128;
  c.run.num_evals = 100;
  c.network.encoder_layers = 1;
  c.network.encoder_width = 256;
  c.network.conv_filters = 16;
  c.network.conv_kernel = 3;
  c.network.init = nn::Init::kOrthogonal;
  return c;
}

namespace {
std::string num(double v) { return format_number(v); }
}  // namespace

void validate(const PpoExperiment& e) {
  validate(e.run);
  validate(e.network);
  require_discrete_actions(e.run, "this PPO");
  const PpoConfig& c = e.algo;
  require_config(c.num_steps >= 1 && c.update_epochs >= 1 && c.num_minibatches >= 1,
                 "num_steps, update_epochs and num_minibatches must be >= 1");
  const int64_t batch = int64_t(e.run.num_envs) * c.num_steps;
  require_config(batch % c.num_minibatches == 0, "num_envs num_steps = " + std::to_string(batch) +
                                                     " is not divisible by "
                                                     "num_minibatches = " +
                                                     std::to_string(c.num_minibatches) +
                                                     "; accepted: a divisor of num_envs num_steps");
  require_config(batch / c.num_minibatches >= 2,
                 "minibatches of " + std::to_string(batch / c.num_minibatches) +
                     " rows; accepted: at least 2 (advantages are normalised per minibatch)");
  require_config(c.gamma >= 0 && c.gamma <= 1, "gamma must be in [0, 1], got " + num(c.gamma));
  require_config(c.gae_lambda >= 0 && c.gae_lambda <= 1,
                 "gae_lambda must be in [0, 1], got " + num(c.gae_lambda));
  require_config(c.clip_coef > 0, "clip_coef must be > 0, got " + num(c.clip_coef));
  require_config(c.ent_coef >= 0 && c.vf_coef >= 0, "ent_coef and vf_coef must be >= 0");
  require_config(c.max_grad_norm >= 0, "max_grad_norm must be >= 0 (0 = off)");
  require_config(c.lr > 0, "lr must be > 0, got " + num(c.lr));
  require_config(c.adam_eps > 0, "adam_eps must be > 0, got " + num(c.adam_eps));
  require_config(c.encoder_gain > 0 && c.actor_gain > 0 && c.critic_gain > 0,
                 "encoder_gain, actor_gain and critic_gain must be > 0");
}

std::vector<std::string> learning_warnings(const PpoExperiment& e) {
  const int64_t rollout = int64_t(e.run.num_envs) * e.algo.num_steps;
  if (e.run.total_timesteps >= rollout) return {};
  return {"total_timesteps = " + std::to_string(e.run.total_timesteps) +
          " is less than one rollout (num_envs num_steps = " + std::to_string(rollout) +
          "): the run collects one whole rollout, " + std::to_string(rollout) +
          " env steps, and updates once; raise --steps or lower num_envs or num_steps"};
}

}  // namespace orthorl::rl
