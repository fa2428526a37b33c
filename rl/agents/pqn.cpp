#include "rl/agents/pqn.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "autograd/ops.hpp"
#include "rl/agents/returns.hpp"
#include "rl/agents/rows.hpp"
#include "rl/core/actions.hpp"

namespace orthorl::rl {

// T = rollout steps, N = training envs, M = minibatch rows, O = observation size, A = actions.

namespace {

// optax.radam's defaults, which purejaxql leaves as they are.
nn::AdamConfig radam_config(double lr) {
  nn::AdamConfig c{lr, 0.9, 0.999, 1e-8};
  c.radam = true;
  return c;
}

// The lr at the end of optax's linear decay in purejaxql (not 0, so that the last step moves).
constexpr double kFinalLr = 1e-20;

int64_t iterations_of(const PqnExperiment& c) {
  const int64_t rollout = int64_t(c.run.num_envs) * c.algo.num_steps;
  return (c.run.total_timesteps + rollout - 1) / rollout;
}

}  // namespace

PqnAgent::PqnAgent(const PqnExperiment& c, uint64_t seed)
    : c_(c),
      envs_(c.run.num_envs, env_factory(c.run), c.run.threads),
      obs_size_(envs_.obs_size()),
      num_actions_(envs_.action_space().n),
      rows_(int64_t(c.run.num_envs) * c.algo.num_steps),
      iterations_(iterations_of(c)),
      rng_(seed, Rng::kStreamAgent),
      net_(envs_.observation_space(), c.network, {{"q", num_actions_}}, seed, c.algo.encoder_gain),
      params_(nn::parameters<float>(net_)),
      radam_(params_, radam_config(c.algo.lr)),
      epsilon_{c.algo.epsilon_start, c.algo.epsilon_finish,
               int64_t(c.algo.epsilon_decay * double(iterations_))},
      lr_{c.algo.lr, c.algo.lr_linear_decay ? kFinalLr : c.algo.lr,
          iterations_ * c.algo.num_epochs * c.algo.num_minibatches} {
  const int n = c.run.num_envs;
  obs_.resize(Shape{int(rows_), obs_size_});
  actions_.resize(size_t(rows_));
  max_q_.resize(size_t(rows_ + n));
  for (auto* v : {&rewards_, &final_max_q_, &returns_}) v->resize(size_t(rows_));
  terminated_.resize(size_t(rows_));
  truncated_.resize(size_t(rows_));
  order_.resize(size_t(rows_));
  truncated_rows_.reserve(size_t(n));
  step_obs_.resize(Shape{n, obs_size_});
}

void PqnAgent::start(uint64_t seed) { envs_.reset(seed); }

double PqnAgent::epsilon() const { return epsilon_(iteration_); }
double PqnAgent::learning_rate() const { return lr_(radam_.t); }

void PqnAgent::iterate() {
  const PqnConfig& a = c_.algo;
  rollout();
  lambda_returns({rewards_, max_q_, final_max_q_, terminated_, truncated_}, a.num_steps,
                 c_.run.num_envs, a.gamma, a.lambda, returns_);
  // num_epochs passes over the rollout, each in a fresh random order.
  const int64_t m = rows_ / a.num_minibatches;
  for (int epoch = 0; epoch < a.num_epochs; ++epoch) {
    std::iota(order_.begin(), order_.end(), 0);
    for (int64_t i = rows_ - 1; i > 0; --i)
      std::swap(order_[size_t(i)], order_[size_t(rng_.integer(uint64_t(i + 1)))]);
    for (int b = 0; b < a.num_minibatches; ++b)
      update(std::span<const int>(order_).subspan(size_t(b * m), size_t(m)));
  }
  ++iteration_;
}

void PqnAgent::max_q(const Tensor& obs, std::span<float> out) {
  act_tape_.clear();
  const auto f = net_.features(act_tape_, act_tape_.leaf(obs));
  const Tensor& q = act_tape_.value(net_.head(act_tape_, 0, f.h));
  argmax_rows(q, greedy_);
  for (int i = 0; i < q.rows(); ++i)
    out[size_t(i)] = q[int64_t(i) * num_actions_ + greedy_[size_t(i)]];
}

// num_steps epsilon-greedy steps of every env; max_a Q of the observations seen, of the final
// observations of truncated episodes and of the last ones.
void PqnAgent::rollout() {
  const int n = c_.run.num_envs, o = obs_size_;
  const double eps = epsilon();
  for (int t = 0; t < c_.algo.num_steps; ++t) {
    const int64_t row0 = int64_t(t) * n;
    const auto obs = envs_.obs();
    std::copy(obs.begin(), obs.end(), step_obs_.data());
    std::copy(obs.begin(), obs.end(), obs_.data() + row0 * o);
    // Q of every env's observation: its max for the targets, its argmax for the greedy envs.
    max_q(step_obs_, std::span<float>(max_q_).subspan(size_t(row0), size_t(n)));
    // One uniform per env, then a random action where it falls below epsilon.
    for (int i = 0; i < n; ++i) {
      const bool explore = rng_.uniform() < eps;
      const int random = int(rng_.integer(uint64_t(num_actions_)));
      actions_[size_t(row0 + i)] = explore ? random : greedy_[size_t(i)];
    }
    envs_.step(std::span<const int>(actions_).subspan(size_t(row0), size_t(n)));
    env_steps_ += n;
    // Rewards and ends; a truncated episode's final observation gets its max Q.
    truncated_rows_.clear();
    for (int i = 0; i < n; ++i) {
      const size_t at = size_t(row0 + i);
      rewards_[at] = float(envs_.rewards()[i]);
      terminated_[at] = envs_.terminated()[i];
      truncated_[at] = envs_.truncated()[i];
      if (truncated_[at] && !terminated_[at]) truncated_rows_.push_back(i);
    }
    train_episodes_.add_ended(envs_);
    if (!truncated_rows_.empty()) {
      copy_rows(envs_.final_obs(), o, truncated_rows_, truncated_obs_);
      truncated_max_q_.resize(truncated_rows_.size());
      max_q(truncated_obs_, truncated_max_q_);
      for (size_t r = 0; r < truncated_rows_.size(); ++r)
        final_max_q_[size_t(row0 + truncated_rows_[r])] = truncated_max_q_[r];
    }
  }
  // max Q of the observations the next rollout starts from: row T.
  const auto obs = envs_.obs();
  std::copy(obs.begin(), obs.end(), step_obs_.data());
  max_q(step_obs_, std::span<float>(max_q_).subspan(size_t(rows_), size_t(n)));
}

double PqnAgent::update(std::span<const int> rows) {
  const PqnConfig& a = c_.algo;
  // The minibatch: observations, actions and lambda-returns of the rows.
  copy_rows(std::span<const float>(obs_.data(), size_t(obs_.numel())), obs_size_, rows, batch_obs_);
  const int m = int(rows.size());
  batch_actions_.resize(size_t(m));
  batch_returns_.resize(Shape{m, 1});
  for (int r = 0; r < m; ++r) {
    batch_actions_[size_t(r)] = actions_[size_t(rows[size_t(r)])];
    batch_returns_[r] = returns_[size_t(rows[size_t(r)])];
  }
  // Loss: 0.5 mean (Q(s, a) - G)^2, the targets constants.
  tape_.clear();
  const auto f = net_.features(tape_, tape_.leaf(batch_obs_));
  const Var qa = autograd::gather(tape_, net_.head(tape_, 0, f.h), batch_actions_);
  const Var loss =
      autograd::mul_scalar(tape_, autograd::mse(tape_, qa, tape_.leaf(batch_returns_)), 0.5);
  const double l = tape_.value(loss)[0];
  if (!std::isfinite(l))
    throw RunError("pqn: the run diverged: the loss is " + format_number(l) + " at env step " +
                   std::to_string(env_steps_) +
                   "; stopped without writing these weights (the last good checkpoint is kept)");
  // Update, with this gradient step's learning rate.
  nn::zero_grad(params_);
  tape_.backward(loss);
  radam_.set_lr(learning_rate());
  radam_.step_clipped(a.max_grad_norm);
  loss_sum_ += l;
  q_sum_ += tape_.value(qa).array().cast<double>().mean();
  ++updates_;
  return l;
}

void PqnAgent::evaluation_policy(const Tensor& obs, PolicyStep& out) {
  eval_tape_.clear();
  const auto f = net_.features(eval_tape_, eval_tape_.leaf(obs));
  greedy_with_values(eval_tape_.value(net_.head(eval_tape_, 0, f.h)), out.actions, out.value);
  out.z = &eval_tape_.value(f.z);
  out.h = &eval_tape_.value(f.h);
}

void PqnAgent::log(MetricsRow& row) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  train_episodes_.log(row);
  row.set("td_loss", updates_ ? loss_sum_ / double(updates_) : kNaN);
  row.set("q_mean", updates_ ? q_sum_ / double(updates_) : kNaN);
  row.set("epsilon", epsilon());
  row.set("lr", learning_rate());
  loss_sum_ = q_sum_ = 0;
  updates_ = 0;
}

void PqnAgent::archive(Archive& ar) {
  ar("env_steps", env_steps_)("iteration", iteration_)("train_episodes", train_episodes_);
  ar("loss_sum", loss_sum_)("q_sum", q_sum_);
  ar("updates", updates_);
  ar("net", net_)("radam", radam_)("rng", rng_)("envs", envs_);
}

namespace {
// The run of a validated config: whole rollouts of num_envs x num_steps env steps, enough to
// cover the budget, and the schedules in iterations and gradient steps.
RunSpec run_spec(const PqnExperiment& c, uint64_t seed) {
  const int64_t rollout = int64_t(c.run.num_envs) * c.algo.num_steps;
  const int64_t iterations = iterations_of(c);
  const nlohmann::json followed = {
      {"rollout", rollout},
      {"iterations", iterations},
      {"env_steps", iterations * rollout},
      {"epsilon_decay_iterations", int64_t(c.algo.epsilon_decay * double(iterations))},
      {"gradient_steps", iterations * c.algo.num_epochs * c.algo.num_minibatches}};
  return {"pqn", c.to_json(), seed, c.run, c.network, followed, PqnExperiment{}.to_json()};
}
}  // namespace

TrainResult train_pqn(const PqnExperiment& c, uint64_t seed, const TrainOptions& options) {
  validate(c);
  Run run(run_spec(c, seed), options);
  PqnAgent agent(c, seed);
  return run.train(agent);
}

SavedAgent restore_pqn(const PqnExperiment& c, uint64_t seed, const std::string& run_dir) {
  validate(c);
  return restore_agent(run_spec(c, seed), std::make_unique<PqnAgent>(c, seed), run_dir);
}

}  // namespace orthorl::rl
