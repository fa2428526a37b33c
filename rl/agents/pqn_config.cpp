#include "rl/agents/pqn_config.hpp"

#include <string>

#include "rl/core/run_writer.hpp"

namespace orthorl::rl {

PqnExperiment pqn_defaults(const std::string& env) {
  PqnExperiment c;
  c.run.env = env;
  c.run.total_timesteps = 10'000'000;
  c.run.num_envs = 128;
  c.run.test_envs = 128;
  c.run.num_evals = 100;
  c.network.encoder_layers = 1;
  c.network.encoder_width = 128;
  c.network.conv_filters = 16;
  c.network.conv_kernel = 3;
  c.network.init = nn::Init::kLecunNormal;
  c.network.encoder_layer_norm = true;
  return c;
}

namespace {
std::string num(double v) { return format_number(v); }
}  // namespace

void validate(const PqnExperiment& e) {
  validate(e.run);
  validate(e.network);
  require_discrete_actions(e.run, "PQN");
  const PqnConfig& c = e.algo;
  require_config(c.num_steps >= 1 && c.num_epochs >= 1 && c.num_minibatches >= 1,
          "num_steps, num_epochs and num_minibatches must be >= 1");
  const int64_t batch = int64_t(e.run.num_envs) * c.num_steps;
  require_config(batch % c.num_minibatches == 0, "num_envs num_steps = " + std::to_string(batch) +
                                              " is not divisible by "
                                              "num_minibatches = " +
                                              std::to_string(c.num_minibatches) +
                                              "; accepted: a divisor of num_envs num_steps");
  require_config(c.gamma >= 0 && c.gamma <= 1, "gamma must be in [0, 1], got " + num(c.gamma));
  require_config(c.lambda >= 0 && c.lambda <= 1, "lambda must be in [0, 1], got " + num(c.lambda));
  require_config(c.lr > 0, "lr must be > 0, got " + num(c.lr));
  require_config(c.max_grad_norm >= 0, "max_grad_norm must be >= 0 (0 = off)");
  require_config(c.epsilon_start >= 0 && c.epsilon_start <= 1 && c.epsilon_finish >= 0 &&
              c.epsilon_finish <= 1,
          "epsilon_start and epsilon_finish must be in [0, 1], got " + num(c.epsilon_start) +
              " and " + num(c.epsilon_finish));
  require_config(c.epsilon_decay >= 0 && c.epsilon_decay <= 1,
          "epsilon_decay must be in [0, 1] (a fraction of the iterations), got " +
              num(c.epsilon_decay));
  require_config(c.encoder_gain > 0, "encoder_gain must be > 0, got " + num(c.encoder_gain));
}

std::vector<std::string> learning_warnings(const PqnExperiment& e) {
  const int64_t rollout = int64_t(e.run.num_envs) * e.algo.num_steps;
  if (e.run.total_timesteps >= rollout) return {};
  return {"total_timesteps = " + std::to_string(e.run.total_timesteps) +
          " is less than one rollout (num_envs num_steps = " + std::to_string(rollout) +
          "): the run collects one whole rollout, " + std::to_string(rollout) +
          " env steps, and updates once; raise --steps or lower num_envs or num_steps"};
}

}  // namespace orthorl::rl
