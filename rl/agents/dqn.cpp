#include "rl/agents/dqn.hpp"

#include <algorithm>
#include <cmath>

#include "autograd/ops.hpp"
#include "rl/core/actions.hpp"

namespace orthorl::rl {

// N = training envs, B = batch, O = observation size, A = actions, D = encoder width,
// k = bottleneck width.

void td_targets(const Tensor& reward, const Tensor& not_terminated, const Tensor& q_next,
                double gamma, Tensor& out) {
  const int b = q_next.rows(), a = q_next.cols();
  out.resize(Shape{b, 1});
  for (int i = 0; i < b; ++i) {
    float best = q_next.data()[int64_t(i) * a];
    for (int j = 1; j < a; ++j) best = std::max(best, q_next.data()[int64_t(i) * a + j]);
    out[i] = reward[i] + float(gamma) * not_terminated[i] * best;
  }
}

void store_step(ReplayBuffer& buffer, std::span<const float> obs_before,
                std::span<const int> actions, const envs::VectorEnv& envs) {
  const int o = envs.obs_size();
  const auto next = envs.final_obs();
  for (int i = 0; i < envs.num_envs(); ++i)
    buffer.add(obs_before.subspan(size_t(i) * o, o), actions[i], float(envs.rewards()[i]),
               next.subspan(size_t(i) * o, o), envs.terminated()[i]);
}

namespace {

int discrete_actions(const envs::VectorEnv& envs, const std::string& id) {
  if (envs.action_space().kind != envs::Space::Kind::kDiscrete)
    throw InputError("dqn: env " + id + " has " + envs.action_space().str() +
                     " actions; DQN needs a discrete action space");
  return envs.action_space().n;
}

}  // namespace

DqnAgent::DqnAgent(const DqnExperiment& c, uint64_t seed)
    : c_(c),
      envs_(c.run.num_envs, env_factory(c.run), c.run.threads),
      obs_size_(envs_.obs_size()),
      num_actions_(discrete_actions(envs_, c.run.env)),
      rng_(seed, Rng::kStreamAgent),
      online_(envs_.observation_space(), c.network, {{"head", num_actions_}}, seed),
      target_(online_.frozen_copy()),
      online_params_(nn::parameters<float>(online_)),
      target_params_(nn::parameters<float>(target_)),
      adam_(online_params_, nn::AdamConfig{c.algo.lr}),
      buffer_(c.algo.buffer_size, obs_size_),
      learning_starts_(schedule(c).learning_starts),
      epsilon_{c.algo.epsilon_start, c.algo.epsilon_final, schedule(c).epsilon_anneal_time} {
  obs_prev_.resize(size_t(c.run.num_envs) * obs_size_);
}

void DqnAgent::start(uint64_t seed) { envs_.reset(seed); }

void DqnAgent::iterate() {
  const DqnConfig& a = c_.algo;
  act_and_store();
  if (env_steps_ > learning_starts_ && buffer_.size() >= a.batch_size &&
      env_steps_ % a.training_interval == 0)
    learn();
  if (env_steps_ % a.target_update_interval == 0)
    polyak_update(target_params_, online_params_, a.tau);
}

// Epsilon-greedy actions for every training env, one step, and the transitions stored.
void DqnAgent::act_and_store() {
  const int n = c_.run.num_envs;
  const double eps = epsilon_(env_steps_);
  const auto obs = envs_.obs();
  std::copy(obs.begin(), obs.end(), obs_prev_.begin());
  // One uniform per env; a random action where it falls below epsilon.
  actions_.resize(n);
  bool need_greedy = false;
  for (int i = 0; i < n; ++i) {
    if (rng_.uniform() < eps) {
      actions_[i] = int(rng_.integer(uint64_t(num_actions_)));
    } else {
      actions_[i] = -1;
      need_greedy = true;
    }
  }
  if (need_greedy) {
    obs_tensor_.resize(Shape{n, obs_size_});
    std::copy(obs.begin(), obs.end(), obs_tensor_.data());
    act_tape_.clear();
    const auto f = online_.features(act_tape_, act_tape_.leaf(obs_tensor_));
    argmax_rows(act_tape_.value(online_.head(act_tape_, 0, f.h)), greedy_);
    for (int i = 0; i < n; ++i)
      if (actions_[i] < 0) actions_[i] = greedy_[i];
  }
  envs_.step(actions_);
  env_steps_ += n;
  // Store (s, a, r, s', terminated); s' is the step's own observation, final if it ended.
  store_step(buffer_, obs_prev_, actions_, envs_);
  train_episodes_.add_ended(envs_);
}

void DqnAgent::learn() {
  buffer_.sample(c_.algo.batch_size, rng_, batch_);
  update(batch_);
}

double DqnAgent::update(const ReplayBuffer::Batch& batch) {
  const DqnConfig& a = c_.algo;
  tape_.clear();
  // Targets: r + gamma (1 - terminated) max_a' Q_target(s', a').
  const auto next = target_.features(tape_, tape_.leaf(batch.next_obs));
  td_targets(batch.reward, batch.not_terminated, tape_.value(target_.head(tape_, 0, next.h)),
             a.gamma, y_);
  // Loss on Q(s, a).
  const auto f = online_.features(tape_, tape_.leaf(batch.obs));
  const Var qa = autograd::gather(tape_, online_.head(tape_, 0, f.h), batch.action);
  const Var y = tape_.leaf(y_);
  const Var loss = a.loss == TdLoss::kHuber ? autograd::huber(tape_, qa, y)
                                            : autograd::mse(tape_, qa, y);
  const double l = tape_.value(loss)[0];
  if (!std::isfinite(l))
    throw RunError("dqn: the run diverged: the TD loss is " + format_number(l) + " at env step " +
                   std::to_string(env_steps_) +
                   "; stopped without writing these weights (the last good checkpoint is kept)");
  // Update.
  nn::zero_grad(online_params_);
  tape_.backward(loss);
  if (a.lr_linear_decay)
    adam_.set_lr(a.lr * (1.0 - double(env_steps_) / double(c_.run.total_timesteps)));
  adam_.step_clipped(a.max_grad_norm);
  loss_sum_ += l;
  q_sum_ += tape_.value(qa).array().cast<double>().mean();
  ++updates_;
  return l;
}

void DqnAgent::evaluation_policy(const Tensor& obs, PolicyStep& out) {
  eval_tape_.clear();
  const auto f = online_.features(eval_tape_, eval_tape_.leaf(obs));
  greedy_with_values(eval_tape_.value(online_.head(eval_tape_, 0, f.h)), out.actions, out.value);
  out.z = &eval_tape_.value(f.z);
  out.h = &eval_tape_.value(f.h);
}

void DqnAgent::log(MetricsRow& row) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  train_episodes_.log(row);
  row.set("td_loss", updates_ ? loss_sum_ / double(updates_) : kNaN);
  row.set("q_mean", updates_ ? q_sum_ / double(updates_) : kNaN);
  row.set("epsilon", epsilon_(env_steps_));
  loss_sum_ = q_sum_ = 0;
  updates_ = 0;
}

void DqnAgent::archive(Archive& ar) {
  ar("env_steps", env_steps_)("train_episodes", train_episodes_);
  ar("loss_sum", loss_sum_)("q_sum", q_sum_);
  ar("updates", updates_);
  ar("online", online_)("target", target_)("adam", adam_)("buffer", buffer_)("rng", rng_);
  ar("envs", envs_);
}

namespace {
// The run of a validated config, with the schedules it follows in env steps.
RunSpec run_spec(const DqnExperiment& c, uint64_t seed) {
  const DqnSchedule s = schedule(c);
  const nlohmann::json followed = {{"learning_starts", s.learning_starts},
                                   {"epsilon_anneal_time", s.epsilon_anneal_time}};
  return {"dqn", c.to_json(), seed, c.run, c.network, followed, DqnExperiment{}.to_json()};
}
}  // namespace

TrainResult train_dqn(const DqnExperiment& c, uint64_t seed, const TrainOptions& options) {
  validate(c);
  Run run(run_spec(c, seed), options);
  DqnAgent agent(c, seed);
  return run.train(agent);
}

SavedAgent restore_dqn(const DqnExperiment& c, uint64_t seed, const std::string& run_dir) {
  validate(c);
  return restore_agent(run_spec(c, seed), std::make_unique<DqnAgent>(c, seed), run_dir);
}

}  // namespace orthorl::rl
