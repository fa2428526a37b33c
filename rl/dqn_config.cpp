#include "rl/dqn_config.hpp"

#include <stdexcept>

#include "envs/registry.hpp"
#include "nn/activation.hpp"
#include "nn/init.hpp"
#include "nn/ortho_projection.hpp"

namespace orthorl::rl {

std::vector<std::string> dqn_preset_names() { return {"cartpole-dqn", "acrobot-dqn"}; }

DqnConfig dqn_preset(const std::string& name) {
  DqnConfig c;  // the defaults are the table's values
  if (name == "cartpole-dqn") {
    c.env = "CartPole-v1";
  } else if (name == "acrobot-dqn") {
    c.env = "Acrobot-v1";
  } else {
    std::string known;
    for (const auto& n : dqn_preset_names()) known += (known.empty() ? "" : ", ") + n;
    throw std::invalid_argument("unknown preset '" + name + "'; accepted: " + known);
  }
  return c;
}

namespace {
void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("config: " + what);
}
}  // namespace

void validate(const DqnConfig& c) {
  envs::make(c.env);  // throws listing the known ids
  require(c.total_timesteps >= 1, "total_timesteps must be >= 1, got " +
                                      std::to_string(c.total_timesteps));
  require(c.num_envs >= 1, "num_envs must be >= 1, got " + std::to_string(c.num_envs));
  require(c.gamma >= 0 && c.gamma <= 1, "gamma must be in [0, 1], got " + std::to_string(c.gamma));
  require(c.lr > 0, "lr must be > 0, got " + std::to_string(c.lr));
  require(c.buffer_size >= c.batch_size && c.batch_size >= 1,
          "need 1 <= batch_size <= buffer_size, got batch_size " + std::to_string(c.batch_size) +
              " and buffer_size " + std::to_string(c.buffer_size));
  require(c.learning_starts >= 0, "learning_starts must be >= 0");
  require(c.training_interval >= 1 && c.target_update_interval >= 1,
          "training_interval and target_update_interval must be >= 1");
  require(c.tau > 0 && c.tau <= 1, "tau must be in (0, 1], got " + std::to_string(c.tau));
  require(c.epsilon_start >= 0 && c.epsilon_start <= 1 && c.epsilon_final >= 0 &&
              c.epsilon_final <= 1 && c.test_epsilon >= 0 && c.test_epsilon <= 1,
          "epsilon_start, epsilon_final and test_epsilon must be in [0, 1]");
  require(c.encoder_layers >= 1 && c.encoder_width >= 1,
          "encoder_layers and encoder_width must be >= 1");
  require(c.head_hidden_layers >= 0 && c.head_width >= 1,
          "head_hidden_layers must be >= 0 and head_width >= 1");
  nn::parse_activation(c.activation);
  nn::parse_init(c.init);
  const auto mode = nn::parse_projection_mode(c.projection);
  nn::parse_projection_init(c.projection_init);
  require(mode == nn::ProjectionMode::kNone || (c.k >= 1 && c.k <= c.encoder_width),
          "k = " + std::to_string(c.k) + " with D = encoder_width = " +
              std::to_string(c.encoder_width) + "; accepted: 1 <= k <= D");
  require(c.loss == "mse" || c.loss == "huber", "loss '" + c.loss + "'; accepted: mse, huber");
  require(c.max_grad_norm >= 0, "max_grad_norm must be >= 0 (0 = off)");
  require(c.test_envs >= 1 && c.num_evals >= 1, "test_envs and num_evals must be >= 1");
  require(c.checkpoint_every_evals >= 1, "checkpoint_every_evals must be >= 1");
  require(c.threads >= 1, "threads must be >= 1, got " + std::to_string(c.threads));
}

}  // namespace orthorl::rl
