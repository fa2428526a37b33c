#include "rl/agents/ppo.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "autograd/ops.hpp"
#include "rl/core/actions.hpp"
#include "rl/agents/returns.hpp"
#include "rl/agents/rows.hpp"

namespace orthorl::rl {

// T = rollout steps, N = training envs, M = minibatch rows, O = observation size, A = actions.

namespace {

// The clipped objective of the file's header on the log-probabilities logp (M, 1) of the taken
// actions; entropy() makes the mean entropy after the policy and value parts, so that the
// discrete tape keeps its node order.
template <typename T, typename Entropy>
PpoLoss clipped_objective(Tape<T>& t, Var logp, Var values, const TensorT<T>& old_logprob,
                          const TensorT<T>& advantage, const TensorT<T>& old_value,
                          const TensorT<T>& ret, const PpoConfig& c, Entropy entropy) {
  using namespace autograd;
  PpoLoss out;
  // Policy: the clipped surrogate on ratio = pi / pi_old.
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
  out.entropy = entropy();
  out.loss = add(t, sub(t, out.pg, mul_scalar(t, out.entropy, c.ent_coef)),
                 mul_scalar(t, out.value, c.vf_coef));
  return out;
}

}  // namespace

template <typename T>
PpoLoss ppo_loss(Tape<T>& t, Var logits, Var values, const TensorT<T>& old_logprob,
                 const TensorT<T>& advantage, const TensorT<T>& old_value, const TensorT<T>& ret,
                 std::span<const int> action, const PpoConfig& c) {
  using namespace autograd;
  const Var logp = gather(t, log_softmax(t, logits), action);  // (M, 1)
  return clipped_objective(t, logp, values, old_logprob, advantage, old_value, ret, c,
                           [&] { return mean(t, entropy(t, logits)); });
}

template <typename T>
PpoLoss ppo_loss(Tape<T>& t, Var mean, Var log_std, Var values, const TensorT<T>& old_logprob,
                 const TensorT<T>& advantage, const TensorT<T>& old_value, const TensorT<T>& ret,
                 const TensorT<T>& action, const PpoConfig& c) {
  using namespace autograd;
  const Var logp = gaussian_log_prob(t, mean, log_std, action);  // (M, 1)
  return clipped_objective(t, logp, values, old_logprob, advantage, old_value, ret, c,
                           [&] { return gaussian_entropy(t, log_std); });
}

template PpoLoss ppo_loss<float>(Tape<float>&, Var, Var, const Tensor&, const Tensor&,
                                 const Tensor&, const Tensor&, std::span<const int>,
                                 const PpoConfig&);
template PpoLoss ppo_loss<double>(Tape<double>&, Var, Var, const Tensor64&, const Tensor64&,
                                  const Tensor64&, const Tensor64&, std::span<const int>,
                                  const PpoConfig&);
template PpoLoss ppo_loss<float>(Tape<float>&, Var, Var, Var, const Tensor&, const Tensor&,
                                 const Tensor&, const Tensor&, const Tensor&, const PpoConfig&);
template PpoLoss ppo_loss<double>(Tape<double>&, Var, Var, Var, const Tensor64&,
                                  const Tensor64&, const Tensor64&, const Tensor64&,
                                  const Tensor64&, const PpoConfig&);

namespace {

// The actor's outputs: |A| logits for a Discrete action space, the A means of a Box's Gaussian.
int policy_outputs(const envs::VectorEnv& envs) {
  const envs::Space& space = envs.action_space();
  return space.kind == envs::Space::Kind::kDiscrete ? space.n : space.numel();
}

// The Box's bounds as floats; none for a Discrete space.
std::vector<float> bounds(const envs::Space& space, bool high) {
  std::vector<float> out;
  for (double v : high ? space.high : space.low) out.push_back(float(v));
  return out;
}

}  // namespace

PpoAgent::PpoAgent(const PpoExperiment& c, uint64_t seed)
    : c_(c),
      envs_(c.run.num_envs, env_factory(c.run), c.run.threads),
      continuous_(envs_.action_space().kind == envs::Space::Kind::kBox),
      obs_size_(envs_.obs_size()),
      num_actions_(policy_outputs(envs_)),
      action_low_(bounds(envs_.action_space(), false)),
      action_high_(bounds(envs_.action_space(), true)),
      rows_(int64_t(c.run.num_envs) * c.algo.num_steps),
      iterations_((c.run.total_timesteps + rows_ - 1) / rows_),
      rng_(seed, Rng::kStreamAgent),
      net_(envs_.observation_space(), c.network,
           {{"actor", num_actions_, c.algo.actor_gain,
             continuous_ ? std::optional(c.algo.log_std_init) : std::nullopt},
            {"critic", 1, c.algo.critic_gain}},
           seed, c.algo.encoder_gain),
      params_(nn::parameters<float>(net_)),
      adam_(params_, nn::AdamConfig{c.algo.lr, 0.9, 0.999, c.algo.adam_eps}) {
  const int n = c.run.num_envs;
  obs_.resize(Shape{int(rows_), obs_size_});
  actions_.resize(size_t(rows_));
  logprobs_.resize(size_t(rows_));
  values_.resize(size_t(rows_ + n));
  for (auto* v : {&rewards_, &final_values_, &advantages_}) v->resize(size_t(rows_));
  for (auto* v : {&terminated_, &truncated_, &dropped_}) v->resize(size_t(rows_));
  order_.resize(size_t(rows_));
  truncated_rows_.reserve(size_t(n));
  probs_.resize(size_t(num_actions_));
  step_obs_.resize(Shape{n, obs_size_});
  if (continuous_) {
    box_actions_.resize(Shape{int(rows_), num_actions_});
    step_sample_.resize(Shape{n, num_actions_});
    step_box_.resize(size_t(n) * size_t(num_actions_));
  }
  if (c.algo.norm_obs) obs_norm_ = ObsNormalizer(obs_size_, c.algo.obs_clip);
}

void PpoAgent::start(uint64_t seed) { envs_.reset(seed); }

PpoAgent::Outputs PpoAgent::policy(Tape<float>& t, const Tensor& obs) {
  Outputs out;
  out.features = net_.features(t, t.leaf(obs));
  out.logits = net_.head(t, 0, out.features.h);
  if (continuous_) out.log_std = net_.heads[0].log_std->use(t);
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

// The observations (N, O) the policy acts on, into step_obs_: with norm_obs merged into the
// normaliser first (merge = true) and normalised, otherwise as they are.
void PpoAgent::observe(std::span<const float> obs, bool merge) {
  if (!c_.algo.norm_obs) {
    std::copy(obs.begin(), obs.end(), step_obs_.data());
    return;
  }
  if (merge) obs_norm_.update(obs);
  obs_norm_.normalize(obs, std::span<float>(step_obs_.data(), size_t(step_obs_.numel())));
}

// a ~ pi(. | s) for every env, into the rollout's row0 rows: one categorical draw per env, or a
// Gaussian sample per Box element (stored unclipped, clipped into step_box_ for the envs).
void PpoAgent::sample_actions(const Outputs& out, int64_t row0) {
  const int n = c_.run.num_envs, a = num_actions_;
  if (!continuous_) {
    const Tensor& logp = act_tape_.value(autograd::log_softmax(act_tape_, out.logits));
    for (int i = 0; i < n; ++i) {
      const float* l = logp.data() + int64_t(i) * a;
      for (int j = 0; j < a; ++j) probs_[size_t(j)] = std::exp(double(l[j]));
      const int act = rng_.categorical(probs_);
      actions_[size_t(row0 + i)] = act;
      logprobs_[size_t(row0 + i)] = l[act];
    }
    return;
  }
  const Tensor& mean = act_tape_.value(out.logits);
  const Tensor& log_std = act_tape_.value(out.log_std);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < a; ++j) {
      const int64_t at = int64_t(i) * a + j;
      step_sample_[at] = float(mean[at] + std::exp(double(log_std[j])) * rng_.normal());
      step_box_[size_t(at)] = std::clamp(step_sample_[at], action_low_[j], action_high_[j]);
    }
  const Tensor& logp =
      act_tape_.value(autograd::gaussian_log_prob(act_tape_, out.logits, out.log_std, step_sample_));
  std::copy_n(step_sample_.data(), int64_t(n) * a, box_actions_.data() + row0 * a);
  std::copy_n(logp.data(), n, logprobs_.data() + row0);
}

// num_steps steps of every env with actions sampled from the policy; the values of the
// observations seen, of the final observations of truncated episodes and of the last ones.
void PpoAgent::rollout() {
  const int n = c_.run.num_envs, o = obs_size_;
  for (int t = 0; t < c_.algo.num_steps; ++t) {
    const int64_t row0 = int64_t(t) * n;
    observe(envs_.obs(), true);
    std::copy_n(step_obs_.data(), int64_t(n) * o, obs_.data() + row0 * o);
    // Act, and keep V(s).
    act_tape_.clear();
    const Outputs out = policy(act_tape_, step_obs_);
    sample_actions(out, row0);
    const Tensor& v = act_tape_.value(out.values);
    std::copy_n(v.data(), n, values_.data() + row0);
    if (continuous_) {
      envs_.step(std::span<const float>(step_box_));
    } else {
      envs_.step(std::span<const int>(actions_).subspan(size_t(row0), size_t(n)));
    }
    env_steps_ += n;
    // Rewards and ends; a truncated episode's final observation gets its value.
    truncated_rows_.clear();
    for (int i = 0; i < n; ++i) {
      const size_t at = size_t(row0 + i);
      rewards_[at] = float(envs_.rewards()[i] * c_.algo.reward_scaling);
      terminated_[at] = envs_.terminated()[i];
      truncated_[at] = envs_.truncated()[i];
      dropped_[at] = envs_.unstable()[i];
      unstable_steps_ += dropped_[at];
      if (truncated_[at] && !terminated_[at]) truncated_rows_.push_back(i);
    }
    train_episodes_.add_ended(envs_);
    if (!truncated_rows_.empty()) {
      copy_rows(envs_.final_obs(), o, truncated_rows_, truncated_obs_);
      if (c_.algo.norm_obs) {
        const std::span<float> rows(truncated_obs_.data(), size_t(truncated_obs_.numel()));
        obs_norm_.normalize(rows, rows);
      }
      act_tape_.clear();
      const Tensor& fv = act_tape_.value(policy(act_tape_, truncated_obs_).values);
      for (size_t r = 0; r < truncated_rows_.size(); ++r)
        final_values_[size_t(row0 + truncated_rows_[r])] = fv[int64_t(r)];
    }
  }
  // V of the observations the next rollout starts from: row T of values.
  observe(envs_.obs(), false);
  act_tape_.clear();
  const Tensor& v = act_tape_.value(policy(act_tape_, step_obs_).values);
  std::copy_n(v.data(), n, values_.data() + rows_);
}

void PpoAgent::advantages() {
  gae({rewards_, values_, final_values_, terminated_, truncated_, dropped_}, c_.algo.num_steps,
      c_.run.num_envs, c_.algo.gamma, c_.algo.gae_lambda, advantages_);
}

// The rollout's rows `rows` as a minibatch; returns A + V as targets, advantages normalised
// over the minibatch ((A - mean) / (std + 1e-8), std with n - 1 as PyTorch's) when norm_adv.
// A dropped row (an unstable step) keeps its advantage 0 and takes no part in the mean and std.
void PpoAgent::gather_minibatch(std::span<const int> rows) {
  const int m = int(rows.size());
  copy_rows(std::span<const float>(obs_.data(), size_t(obs_.numel())), obs_size_, rows,
            batch_.obs);
  if (continuous_) {
    copy_rows(std::span<const float>(box_actions_.data(), size_t(box_actions_.numel())),
              num_actions_, rows, batch_.box_action);
  } else {
    batch_.action.resize(size_t(m));
  }
  for (Tensor* t : {&batch_.logprob, &batch_.advantage, &batch_.value, &batch_.ret})
    t->resize(Shape{m, 1});
  double mean = 0;
  int kept = 0;
  for (int r = 0; r < m; ++r) {
    const size_t at = size_t(rows[size_t(r)]);
    if (!continuous_) batch_.action[size_t(r)] = actions_[at];
    batch_.logprob[r] = logprobs_[at];
    batch_.value[r] = values_[at];
    batch_.ret[r] = advantages_[at] + values_[at];
    batch_.advantage[r] = advantages_[at];
    if (dropped_[at]) continue;
    mean += advantages_[at];
    ++kept;
  }
  if (!c_.algo.norm_adv || kept == 0) return;
  mean /= kept;
  double sq = 0;
  for (int r = 0; r < m; ++r)
    if (!dropped_[size_t(rows[size_t(r)])])
      sq += (batch_.advantage[r] - mean) * (batch_.advantage[r] - mean);
  const double scale = kept > 1 ? 1.0 / (std::sqrt(sq / (kept - 1)) + 1e-8) : 1.0;
  for (int r = 0; r < m; ++r)
    if (!dropped_[size_t(rows[size_t(r)])])
      batch_.advantage[r] = float((batch_.advantage[r] - mean) * scale);
}

double PpoAgent::update(const PpoBatch& batch) {
  const PpoConfig& a = c_.algo;
  tape_.clear();
  const Outputs out = policy(tape_, batch.obs);
  const PpoLoss l =
      continuous_ ? ppo_loss(tape_, out.logits, out.log_std, out.values, batch.logprob,
                             batch.advantage, batch.value, batch.ret, batch.box_action, a)
                  : ppo_loss(tape_, out.logits, out.values, batch.logprob, batch.advantage,
                             batch.value, batch.ret, batch.action, a);
  const double loss = tape_.value(l.loss)[0];
  if (!std::isfinite(loss))
    throw RunError("ppo: the run diverged: the loss is " + format_number(loss) +
                   " at env step " + std::to_string(env_steps_) +
                   "; stopped without writing these weights (the last good checkpoint is kept)");
  // Update.
  nn::zero_grad(params_);
  tape_.backward(l.loss);
  adam_.step_clipped(a.max_grad_norm);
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
  // The policy's mode: the argmax of the logits, or the Gaussian's mean clipped to the Box.
  const Tensor* in = &obs;
  if (c_.algo.norm_obs) {
    eval_obs_.resize(obs.shape());
    obs_norm_.normalize(std::span<const float>(obs.data(), size_t(obs.numel())),
                        std::span<float>(eval_obs_.data(), size_t(eval_obs_.numel())));
    in = &eval_obs_;
  }
  eval_tape_.clear();
  const Outputs o = policy(eval_tape_, *in);
  if (continuous_) {
    const Tensor& mean = eval_tape_.value(o.logits);
    out.box.resize(size_t(mean.numel()));
    for (int64_t at = 0; at < mean.numel(); ++at) {
      const int j = int(at % num_actions_);
      out.box[size_t(at)] = std::clamp(mean[at], action_low_[j], action_high_[j]);
    }
  } else {
    argmax_rows(eval_tape_.value(o.logits), out.actions);
  }
  const Tensor& v = eval_tape_.value(o.values);
  out.value.assign(v.data(), v.data() + v.numel());
  out.z = &eval_tape_.value(o.features.z);
  out.h = &eval_tape_.value(o.features.h);
}

void PpoAgent::log(MetricsRow& row) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  auto per_update = [&](double sum) { return updates_ ? sum / double(updates_) : kNaN; };
  train_episodes_.log(row);
  row.set("pg_loss", per_update(pg_sum_));
  row.set("value_loss", per_update(value_sum_));
  row.set("entropy", per_update(entropy_sum_));
  row.set("approx_kl", per_update(kl_sum_));
  row.set("clip_fraction", per_update(clip_sum_));
  row.set("lr", adam_.cfg.lr);
  if (continuous_) {
    const Tensor& log_std = net_.heads[0].log_std->value;
    double std_sum = 0;
    for (int64_t j = 0; j < log_std.numel(); ++j) std_sum += std::exp(double(log_std[j]));
    row.set("unstable_steps", double(unstable_steps_));
    row.set("action_std", std_sum / double(log_std.numel()));
  }
  pg_sum_ = value_sum_ = entropy_sum_ = kl_sum_ = clip_sum_ = 0;
  updates_ = unstable_steps_ = 0;
}

void PpoAgent::archive(Archive& ar) {
  ar("env_steps", env_steps_)("iteration", iteration_)("train_episodes", train_episodes_);
  ar("pg_sum", pg_sum_)("value_sum", value_sum_);
  ar("entropy_sum", entropy_sum_)("kl_sum", kl_sum_)("clip_sum", clip_sum_)("updates", updates_);
  ar("net", net_)("adam", adam_)("rng", rng_)("envs", envs_);
  // Fields of continuous control only, so that a discrete run's checkpoint is as it was.
  if (continuous_) ar("unstable_steps", unstable_steps_);
  if (c_.algo.norm_obs) ar("obs_norm", obs_norm_);
}

namespace {
// The run of a validated config: whole rollouts of num_envs x num_steps env steps, enough to
// cover the budget.
RunSpec run_spec(const PpoExperiment& c, uint64_t seed) {
  const int64_t rollout = int64_t(c.run.num_envs) * c.algo.num_steps;
  const int64_t iterations = (c.run.total_timesteps + rollout - 1) / rollout;
  const nlohmann::json followed = {
      {"rollout", rollout}, {"iterations", iterations}, {"env_steps", iterations * rollout}};
  return {"ppo", c.to_json(), seed, c.run, c.network, followed, PpoExperiment{}.to_json()};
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
