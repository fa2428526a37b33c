#include "rl/agents/ppo.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "autograd/ops.hpp"
#include "rl/agents/returns.hpp"
#include "rl/agents/rows.hpp"

namespace orthorl::rl {

// T = rollout steps, N = training envs, M = minibatch rows, O = observation size, A = actions.

template <typename T>
PpoLoss ppo_loss(Tape<T>& t, Var logits, Var values, const TensorT<T>& old_logprob,
                 const TensorT<T>& advantage, const TensorT<T>& old_value, const TensorT<T>& ret,
                 std::span<const int> action, const PpoConfig& c) {
  using namespace autograd;
  PpoLoss out;
  // Policy: the clipped surrogate on ratio = pi / pi_old.
  const Var logp = gather(t, log_softmax(t, logits), action);  // (M, 1)
  out.log_ratio = sub(t, logp, t.leaf(old_logprob));
  const Var ratio = exp(t, out.log_ratio);
  const Var neg_adv = neg(t, t.leaf(advantage));
  out.pg = mean(t, maximum(t, mul(t, ratio, neg_adv),
                           mul(t, clamp(t, ratio, 1 - c.clip_coef, 1 + c.clip_coef), neg_adv)));
  // Value: squared error, or the larger of it and the clipped value's.
  const Var r = t.leaf(ret);
  Var v_loss = square(t, sub(t, values, r));
  if (c.clip_vloss) {
    const Var old = t.leaf(old_value);
    const Var clipped = add(t, old, clamp(t, sub(t, values, old), -c.clip_coef, c.clip_coef));
    v_loss = maximum(t, v_loss, square(t, sub(t, clipped, r)));
  }
  out.value = mul_scalar(t, mean(t, v_loss), 0.5);
  // Entropy bonus and the total.
  out.entropy = mean(t, entropy(t, logits));
  out.loss = add(t, sub(t, out.pg, mul_scalar(t, out.entropy, c.ent_coef)),
                 mul_scalar(t, out.value, c.vf_coef));
  return out;
}

template PpoLoss ppo_loss<float>(Tape<float>&, Var, Var, const Tensor&, const Tensor&,
                                 const Tensor&, const Tensor&, std::span<const int>,
                                 const PpoConfig&);
template PpoLoss ppo_loss<double>(Tape<double>&, Var, Var, const Tensor64&, const Tensor64&,
                                  const Tensor64&, const Tensor64&, std::span<const int>,
                                  const PpoConfig&);

namespace {

int discrete_actions(const envs::VectorEnv& envs, const std::string& id) {
  if (envs.action_space().kind != envs::Space::Kind::kDiscrete)
    throw InputError("ppo: env " + id + " has " + envs.action_space().str() +
                     " actions; this PPO needs a discrete action space");
  return envs.action_space().n;
}

}  // namespace

PpoAgent::PpoAgent(const PpoExperiment& c, uint64_t seed)
    : c_(c),
      envs_(c.run.num_envs, env_factory(c.run), c.run.threads),
      obs_size_(envs_.obs_size()),
      num_actions_(discrete_actions(envs_, c.run.env)),
      rows_(int64_t(c.run.num_envs) * c.algo.num_steps),
      iterations_((c.run.total_timesteps + rows_ - 1) / rows_),
      init_rng_(seed, Rng::kStreamInit),
      projection_rng_(seed, Rng::kStreamProjection),
      rng_(seed, Rng::kStreamAgent),
      net_(envs_.observation_space(), c.network,
           {{"actor", num_actions_, c.algo.actor_gain}, {"critic", 1, c.algo.critic_gain}},
           init_rng_, projection_rng_, c.algo.encoder_gain),
      params_(nn::parameters<float>(net_)),
      adam_(params_, nn::AdamConfig{c.algo.lr, 0.9, 0.999, c.algo.adam_eps}) {
  const int n = c.run.num_envs;
  obs_.resize(Shape{int(rows_), obs_size_});
  actions_.resize(size_t(rows_));
  logprobs_.resize(size_t(rows_));
  values_.resize(size_t(rows_ + n));
  for (auto* v : {&rewards_, &final_values_, &advantages_}) v->resize(size_t(rows_));
  terminated_.resize(size_t(rows_));
  truncated_.resize(size_t(rows_));
  order_.resize(size_t(rows_));
  truncated_rows_.reserve(size_t(n));
  probs_.resize(size_t(num_actions_));
  step_obs_.resize(Shape{n, obs_size_});
}

void PpoAgent::start(uint64_t seed) { envs_.reset(seed); }

PpoAgent::Outputs PpoAgent::policy(Tape<float>& t, const Tensor& obs) {
  Outputs out;
  out.features = net_.features(t, t.leaf(obs));
  out.logits = net_.head(t, 0, out.features.h);
  out.values = net_.head(t, 1, out.features.h);
  return out;
}

void PpoAgent::iterate() {
  const PpoConfig& a = c_.algo;
  // The learning rate of this iteration: lr (1 - iteration / iterations).
  if (a.anneal_lr) adam_.set_lr(a.lr * (1.0 - double(iteration_) / double(iterations_)));
  rollout();
  advantages();
  // update_epochs passes over the rollout, each in a fresh random order.
  const int64_t m = minibatch_rows();
  for (int epoch = 0; epoch < a.update_epochs; ++epoch) {
    std::iota(order_.begin(), order_.end(), 0);
    for (int64_t i = rows_ - 1; i > 0; --i)
      std::swap(order_[size_t(i)], order_[size_t(rng_.integer(uint64_t(i + 1)))]);
    for (int b = 0; b < a.num_minibatches; ++b) {
      gather_minibatch(std::span<const int>(order_).subspan(size_t(b * m), size_t(m)));
      update(batch_);
    }
  }
  ++iteration_;
}

// num_steps steps of every env with actions sampled from the policy; the values of the
// observations seen, of the final observations of truncated episodes and of the last ones.
void PpoAgent::rollout() {
  const int n = c_.run.num_envs, o = obs_size_;
  for (int t = 0; t < c_.algo.num_steps; ++t) {
    const int64_t row0 = int64_t(t) * n;
    const auto obs = envs_.obs();
    std::copy(obs.begin(), obs.end(), step_obs_.data());
    std::copy(obs.begin(), obs.end(), obs_.data() + row0 * o);
    // Sample a ~ pi(. | s) from the log-probabilities, one categorical draw per env.
    act_tape_.clear();
    const Outputs out = policy(act_tape_, step_obs_);
    const Tensor& logp = act_tape_.value(autograd::log_softmax(act_tape_, out.logits));
    const Tensor& v = act_tape_.value(out.values);
    for (int i = 0; i < n; ++i) {
      const float* l = logp.data() + int64_t(i) * num_actions_;
      for (int j = 0; j < num_actions_; ++j) probs_[size_t(j)] = std::exp(double(l[j]));
      const int act = rng_.categorical(probs_);
      actions_[size_t(row0 + i)] = act;
      logprobs_[size_t(row0 + i)] = l[act];
      values_[size_t(row0 + i)] = v[i];
    }
    envs_.step(std::span<const int>(actions_).subspan(size_t(row0), size_t(n)));
    env_steps_ += n;
    // Rewards and ends; a truncated episode's final observation gets its value.
    truncated_rows_.clear();
    for (int i = 0; i < n; ++i) {
      const size_t at = size_t(row0 + i);
      rewards_[at] = float(envs_.rewards()[i]);
      terminated_[at] = envs_.terminated()[i];
      truncated_[at] = envs_.truncated()[i];
      if (truncated_[at] && !terminated_[at]) truncated_rows_.push_back(i);
      if (envs_.done(i)) {
        train_return_sum_ += envs_.episode_return()[i];
        ++train_episodes_;
      }
    }
    if (!truncated_rows_.empty()) {
      copy_rows(envs_.final_obs(), o, truncated_rows_, truncated_obs_);
      act_tape_.clear();
      const Tensor& fv = act_tape_.value(policy(act_tape_, truncated_obs_).values);
      for (size_t r = 0; r < truncated_rows_.size(); ++r)
        final_values_[size_t(row0 + truncated_rows_[r])] = fv[int64_t(r)];
    }
  }
  // V of the observations the next rollout starts from: row T of values.
  const auto obs = envs_.obs();
  std::copy(obs.begin(), obs.end(), step_obs_.data());
  act_tape_.clear();
  const Tensor& v = act_tape_.value(policy(act_tape_, step_obs_).values);
  std::copy_n(v.data(), n, values_.data() + rows_);
}

void PpoAgent::advantages() {
  gae({rewards_, values_, final_values_, terminated_, truncated_}, c_.algo.num_steps,
      c_.run.num_envs, c_.algo.gamma, c_.algo.gae_lambda, advantages_);
}

// The rollout's rows `rows` as a minibatch; returns A + V as targets, advantages normalised
// over the minibatch ((A - mean) / (std + 1e-8), std with n - 1 as PyTorch's) when norm_adv.
void PpoAgent::gather_minibatch(std::span<const int> rows) {
  const int m = int(rows.size());
  copy_rows(std::span<const float>(obs_.data(), size_t(obs_.numel())), obs_size_, rows,
            batch_.obs);
  batch_.action.resize(size_t(m));
  for (Tensor* t : {&batch_.logprob, &batch_.advantage, &batch_.value, &batch_.ret})
    t->resize(Shape{m, 1});
  double mean = 0;
  for (int r = 0; r < m; ++r) {
    const size_t at = size_t(rows[size_t(r)]);
    batch_.action[size_t(r)] = actions_[at];
    batch_.logprob[r] = logprobs_[at];
    batch_.value[r] = values_[at];
    batch_.ret[r] = advantages_[at] + values_[at];
    batch_.advantage[r] = advantages_[at];
    mean += advantages_[at];
  }
  if (!c_.algo.norm_adv) return;
  mean /= m;
  double sq = 0;
  for (int r = 0; r < m; ++r) sq += (batch_.advantage[r] - mean) * (batch_.advantage[r] - mean);
  const double scale = 1.0 / (std::sqrt(sq / (m - 1)) + 1e-8);
  for (int r = 0; r < m; ++r) batch_.advantage[r] = float((batch_.advantage[r] - mean) * scale);
}

double PpoAgent::update(const PpoBatch& batch) {
  const PpoConfig& a = c_.algo;
  tape_.clear();
  const Outputs out = policy(tape_, batch.obs);
  const PpoLoss l = ppo_loss(tape_, out.logits, out.values, batch.logprob, batch.advantage,
                             batch.value, batch.ret, batch.action, a);
  const double loss = tape_.value(l.loss)[0];
  if (!std::isfinite(loss))
    throw RunError("ppo: the run diverged: the loss is " + format_number(loss) +
                   " at env step " + std::to_string(env_steps_) +
                   "; stopped without writing these weights (the last good checkpoint is kept)");
  // Update.
  nn::zero_grad(params_);
  tape_.backward(l.loss);
  if (a.max_grad_norm > 0) nn::clip_grad_norm(params_, a.max_grad_norm);
  adam_.step();
  // Diagnostics: the loss parts, approximate KL and the clipped fraction.
  const Tensor& log_ratio = tape_.value(l.log_ratio);
  double kl = 0, clipped = 0;
  for (int64_t i = 0; i < log_ratio.numel(); ++i) {
    const double lr = log_ratio[i], ratio = std::exp(lr);
    kl += (ratio - 1) - lr;
    clipped += std::abs(ratio - 1) > a.clip_coef;
  }
  pg_sum_ += tape_.value(l.pg)[0];
  value_sum_ += tape_.value(l.value)[0];
  entropy_sum_ += tape_.value(l.entropy)[0];
  kl_sum_ += kl / double(log_ratio.numel());
  clip_sum_ += clipped / double(log_ratio.numel());
  ++updates_;
  return loss;
}

void PpoAgent::evaluation_policy(const Tensor& obs, PolicyStep& out) {
  eval_tape_.clear();
  const Outputs o = policy(eval_tape_, obs);
  argmax_rows(eval_tape_.value(o.logits), out.actions);
  out.z = &eval_tape_.value(o.features.z);
  out.h = &eval_tape_.value(o.features.h);
}

void PpoAgent::log(MetricsRow& row) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  auto per_update = [&](double sum) { return updates_ ? sum / double(updates_) : kNaN; };
  row.set("train_return_mean", train_episodes_ ? train_return_sum_ / double(train_episodes_) : kNaN);
  row.set("train_episodes", double(train_episodes_));
  row.set("pg_loss", per_update(pg_sum_));
  row.set("value_loss", per_update(value_sum_));
  row.set("entropy", per_update(entropy_sum_));
  row.set("approx_kl", per_update(kl_sum_));
  row.set("clip_fraction", per_update(clip_sum_));
  row.set("lr", adam_.cfg.lr);
  train_return_sum_ = pg_sum_ = value_sum_ = entropy_sum_ = kl_sum_ = clip_sum_ = 0;
  train_episodes_ = updates_ = 0;
}

void PpoAgent::archive(Archive& ar) {
  ar("env_steps", env_steps_)("iteration", iteration_)("train_return_sum", train_return_sum_);
  ar("train_episodes", train_episodes_)("pg_sum", pg_sum_)("value_sum", value_sum_);
  ar("entropy_sum", entropy_sum_)("kl_sum", kl_sum_)("clip_sum", clip_sum_)("updates", updates_);
  ar("net", net_)("adam", adam_)("rng", rng_)("envs", envs_);
}

namespace {
// The run of a validated config: whole rollouts of num_envs x num_steps env steps, enough to
// cover the budget.
RunSpec run_spec(const PpoExperiment& c, uint64_t seed) {
  const int64_t rollout = int64_t(c.run.num_envs) * c.algo.num_steps;
  const int64_t iterations = (c.run.total_timesteps + rollout - 1) / rollout;
  const nlohmann::json followed = {
      {"rollout", rollout}, {"iterations", iterations}, {"env_steps", iterations * rollout}};
  return {"ppo", c.to_json(), seed, c.run, c.network, followed};
}
}  // namespace

TrainResult train_ppo(const PpoExperiment& c, uint64_t seed, const TrainOptions& options) {
  validate(c);
  Run run(run_spec(c, seed), options);
  PpoAgent agent(c, seed);
  return run.train(agent);
}

SavedAgent restore_ppo(const PpoExperiment& c, uint64_t seed, const std::string& run_dir) {
  validate(c);
  return restore_agent(run_spec(c, seed), std::make_unique<PpoAgent>(c, seed), run_dir);
}

}  // namespace orthorl::rl
