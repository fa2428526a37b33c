#include "rl/agents/dqn_config.hpp"

#include <algorithm>
#include <cmath>

#include "rl/core/run_writer.hpp"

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

DqnSchedule schedule(const DqnExperiment& e) {
  const DqnConfig& c = e.algo;
  const double total = double(e.run.total_timesteps);
  const auto steps = [&](int64_t absolute, double fraction) {
    return absolute >= 0 ? absolute : std::llround(fraction * total);
  };
  return {steps(c.learning_starts, c.learning_starts_fraction),
          std::max<int64_t>(1, steps(c.epsilon_anneal_time, c.epsilon_anneal_fraction))};
}

std::vector<std::string> learning_warnings(const DqnExperiment& e) {
  const DqnConfig& c = e.algo;
  const int64_t total = e.run.total_timesteps;
  const DqnSchedule s = schedule(e);
  const std::string run = "the run has total_timesteps = " + std::to_string(total);
  const std::string starts =
      c.learning_starts >= 0
          ? "learning_starts = " + std::to_string(s.learning_starts)
          : "learning_starts_fraction = " + format_number(c.learning_starts_fraction) + ", i.e. " +
                std::to_string(s.learning_starts) + " env steps";
  std::vector<std::string> out;
  if (s.learning_starts >= total)
    out.push_back("the run never learns: " + starts + " is at or after its last step (" + run +
                  "); lower learning_starts_fraction or learning_starts, or raise --steps");
  if (c.batch_size > total)
    out.push_back("the run never learns: batch_size = " + std::to_string(c.batch_size) +
                  " is more transitions than it collects (" + run + ")");
  if (c.buffer_size > total)
    out.push_back("the replay buffer (buffer_size = " + std::to_string(c.buffer_size) +
                  ") is larger than the run (" + run + "): it never fills, so no transition is "
                  "ever dropped; lower buffer_size or raise --steps");
  return out;
}

void validate(const DqnExperiment& e) {
  validate(e.run);
  validate(e.network);
  require_discrete_actions(e.run, "DQN");
  const DqnConfig& c = e.algo;
  require_config(c.gamma >= 0 && c.gamma <= 1,
                 "gamma must be in [0, 1], got " + std::to_string(c.gamma));
  require_config(c.lr > 0, "lr must be > 0, got " + std::to_string(c.lr));
  require_config(c.buffer_size >= c.batch_size && c.batch_size >= 1,
                 "need 1 <= batch_size <= buffer_size, got batch_size " +
                     std::to_string(c.batch_size) + " and buffer_size " +
                     std::to_string(c.buffer_size));
  require_config(c.learning_starts_fraction >= 0 && c.learning_starts_fraction <= 1,
                 "learning_starts_fraction must be in [0, 1], got " +
                     std::to_string(c.learning_starts_fraction));
  require_config(
      c.learning_starts >= -1,
      "learning_starts must be >= 0 (env steps), or -1 to follow learning_starts_fraction; "
      "got " +
          std::to_string(c.learning_starts));
  require_config(c.training_interval >= 1 && c.target_update_interval >= 1,
                 "training_interval and target_update_interval must be >= 1");
  require_config(c.tau > 0 && c.tau <= 1, "tau must be in (0, 1], got " + std::to_string(c.tau));
  require_config(
      c.epsilon_start >= 0 && c.epsilon_start <= 1 && c.epsilon_final >= 0 && c.epsilon_final <= 1,
      "epsilon_start and epsilon_final must be in [0, 1]");
  require_config(c.epsilon_anneal_fraction > 0, "epsilon_anneal_fraction must be > 0, got " +
                                                    std::to_string(c.epsilon_anneal_fraction));
  require_config(c.epsilon_anneal_time == -1 || c.epsilon_anneal_time >= 1,
                 "epsilon_anneal_time must be >= 1 (env steps), or -1 to follow "
                 "epsilon_anneal_fraction; got " +
                     std::to_string(c.epsilon_anneal_time));
  require_config(c.max_grad_norm >= 0, "max_grad_norm must be >= 0 (0 = off)");
}

}  // namespace orthorl::rl
