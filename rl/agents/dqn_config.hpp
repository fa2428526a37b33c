// DQN's own hyperparameters, each with the default of the paper's Table "Classic Control DQN
// hyperparameters" (Appendix A), which follows purejaxrl's dqn.py; the table's schedules in env
// steps are held as fractions of its 500k-step budget (DqnSchedule). The run and network parts
// of the config are rl/core/config.hpp's; together they are a DqnExperiment.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "rl/core/config.hpp"

namespace orthorl::rl {

enum class TdLoss { kMse, kHuber };
TdLoss parse_td_loss(const std::string& name);  // "mse" | "huber"; InputError otherwise
std::string to_string(TdLoss l);
void to_json(nlohmann::json& j, TdLoss l);
void from_json(const nlohmann::json& j, TdLoss& l);

struct DqnConfig {
  double gamma = 0.99;
  double lr = 2.5e-4;
  bool lr_linear_decay = false;
  int buffer_size = 10000;
  int batch_size = 128;
  double learning_starts_fraction = 0.02;
  int64_t learning_starts = -1;
  int training_interval = 10;
  int64_t target_update_interval = 500;
  double tau = 1.0;
  double epsilon_start = 1.0;
  double epsilon_final = 0.05;
  double epsilon_anneal_fraction = 0.5;
  int64_t epsilon_anneal_time = -1;
  TdLoss loss = TdLoss::kMse;
  double max_grad_norm = 0;
};

// Every key with one line on what it means and where its default comes from
// (rl/core/config.hpp).
template <typename C, typename F>
  requires std::same_as<std::remove_const_t<C>, DqnConfig>
void for_each_key(C& c, F&& f) {
  using enum KeySource;
  f("gamma", c.gamma, "discount", kPaper);
  f("lr", c.lr, "Adam learning rate", kPaper);
  f("lr_linear_decay", c.lr_linear_decay, "decay lr linearly to 0 over total_timesteps", kPaper);
  f("buffer_size", c.buffer_size, "replay capacity (transitions)", kPaper);
  f("batch_size", c.batch_size, "transitions per gradient step", kPaper);
  f("learning_starts_fraction", c.learning_starts_fraction,
    "fraction of total_timesteps before the first gradient step (the table's 10,000 of 500k)",
    kPaper);
  f("learning_starts", c.learning_starts,
    "the same in env steps, overriding the fraction; -1: follow the fraction", kOurs);
  f("training_interval", c.training_interval,
    "env steps between gradient steps (10: one per vector step)", kPaper);
  f("target_update_interval", c.target_update_interval, "env steps between target updates",
    kPaper);
  f("tau", c.tau, "Polyak factor of the target update (1: a hard copy)", kPaper);
  f("epsilon_start", c.epsilon_start, "exploration epsilon at step 0", kPaper);
  f("epsilon_final", c.epsilon_final, "epsilon after the linear anneal", kPaper);
  f("epsilon_anneal_fraction", c.epsilon_anneal_fraction,
    "fraction of total_timesteps the epsilon anneal takes (the table's 250k of 500k)", kPaper);
  f("epsilon_anneal_time", c.epsilon_anneal_time,
    "the same in env steps, overriding the fraction; -1: follow the fraction", kOurs);
  f("loss", c.loss, "TD loss: mse or huber", kPurejaxrl);
  f("max_grad_norm", c.max_grad_norm, "global gradient-norm clip; 0: off", kPurejaxrl);
}

inline void to_json(nlohmann::json& j, const DqnConfig& c) { keys_to_json(j, c); }
inline void from_json(const nlohmann::json& j, DqnConfig& c) { keys_from_json(j, c); }

using DqnExperiment = ExperimentConfig<DqnConfig>;

// The schedules in env steps, as the run follows them. The paper's table gives them for its
// 500k-step budget (learning starts 10,000, epsilon anneal 250,000); the config holds them as
// fractions of total_timesteps, so that --steps scales them, unless a key in env steps is set.
struct DqnSchedule {
  int64_t learning_starts;
  int64_t epsilon_anneal_time;
};
DqnSchedule schedule(const DqnExperiment& c);

// Range checks of every part; InputError naming the key, its value and what is accepted.
void validate(const DqnExperiment& c);

// Why a valid config can never learn, or learns from a buffer it never fills: one sentence per
// reason, empty if none (the command warns, or refuses under --strict).
std::vector<std::string> learning_warnings(const DqnExperiment& c);

}  // namespace orthorl::rl
