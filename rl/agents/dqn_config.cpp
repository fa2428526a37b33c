#include "rl/agents/dqn_config.hpp"

namespace orthorl::rl {

TdLoss parse_td_loss(const std::string& name) {
  if (name == "mse") return TdLoss::kMse;
  if (name == "huber") return TdLoss::kHuber;
  throw InputError("unknown loss '" + name + "'; accepted: mse, huber");
}

std::string to_string(TdLoss l) { return l == TdLoss::kMse ? "mse" : "huber"; }
void to_json(nlohmann::json& j, TdLoss l) { j = to_string(l); }
void from_json(const nlohmann::json& j, TdLoss& l) {
  if (!j.is_string()) throw InputError("config: loss takes a name, got " + j.dump());
  l = parse_td_loss(j.get<std::string>());
}

namespace {
void require(bool ok, const std::string& what) {
  if (!ok) throw InputError("config: " + what);
}
}  // namespace

void validate(const DqnExperiment& e) {
  validate(e.run);
  validate(e.network);
  const DqnConfig& c = e.algo;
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
              c.epsilon_final <= 1,
          "epsilon_start and epsilon_final must be in [0, 1]");
  require(c.epsilon_anneal_time >= 1, "epsilon_anneal_time must be >= 1");
  require(c.max_grad_norm >= 0, "max_grad_norm must be >= 0 (0 = off)");
}

}  // namespace orthorl::rl
