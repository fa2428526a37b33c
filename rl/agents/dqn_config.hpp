// DQN's own hyperparameters, each with the default of the paper's Table "Classic Control DQN
// hyperparameters" (Appendix A), which follows purejaxrl's dqn.py. The run and network parts
// of the config are rl/core/config.hpp's; together they are a DqnExperiment.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "rl/core/config.hpp"

namespace orthorl::rl {

enum class TdLoss { kMse, kHuber };
TdLoss parse_td_loss(const std::string& name);  // "mse" | "huber"; InputError otherwise
std::string to_string(TdLoss l);
void to_json(nlohmann::json& j, TdLoss l);
void from_json(const nlohmann::json& j, TdLoss& l);

struct DqnConfig {
  double gamma = 0.99;                   // discount
  double lr = 2.5e-4;                    // Adam learning rate
  bool lr_linear_decay = false;          // decay lr linearly to 0 over training
  int buffer_size = 10000;               // replay capacity (transitions)
  int batch_size = 128;                  // transitions per gradient step
  int64_t learning_starts = 10000;       // env steps before the first gradient step
  int training_interval = 10;            // env steps between gradient steps (one per vector step)
  int64_t target_update_interval = 500;  // env steps between target updates
  double tau = 1.0;                      // Polyak factor of the target update (1 = hard copy)
  double epsilon_start = 1.0;            // epsilon-greedy at step 0
  double epsilon_final = 0.05;           // after the anneal
  int64_t epsilon_anneal_time = 250000;  // env steps of the linear anneal
  TdLoss loss = TdLoss::kMse;            // mse (purejaxrl) or huber
  double max_grad_norm = 0;              // global-norm clip; 0 = off (purejaxrl: off)
};

NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(DqnConfig, gamma, lr, lr_linear_decay,
                                                buffer_size, batch_size, learning_starts,
                                                training_interval, target_update_interval, tau,
                                                epsilon_start, epsilon_final,
                                                epsilon_anneal_time, loss, max_grad_norm)

using DqnExperiment = ExperimentConfig<DqnConfig>;

// Range checks of every part; InputError naming the key, its value and what is accepted.
void validate(const DqnExperiment& c);

}  // namespace orthorl::rl
