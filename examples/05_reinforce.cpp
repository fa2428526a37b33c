// Example 5, write your own agent: REINFORCE with a learned baseline (Williams 1992) on the
// shared run machinery. This program is the orthorl command with one more agent registered,
// so train, sweep and report run it as they run DQN:
//   05_reinforce train --preset cartpole-reinforce --k 2 --seed 0 --out runs/rf
// Each step samples a ~ pi(. | s) = softmax(actor(h)) in every env and keeps the episode's
// (s, a, r). An ended episode's returns G_t = r_t + gamma G_{t+1} (a time limit bootstraps from
// V of the final observation; a terminal state does not) go to the batch; every
// `episodes_per_update` episodes, one gradient step on
//   L = -mean_t log pi(a_t | s_t) (G_t - V(s_t)) + value_coef mean_t (V(s_t) - G_t)^2,
// with V held constant inside the advantage. Shapes: N envs, O observation, T batch steps.
#include <cmath>

#include "autograd/ops.hpp"
#include "cli/app.hpp"
#include "nn/optim.hpp"
#include "rl/core/actions.hpp"
#include "rl/core/network.hpp"
#include "rl/core/train_episodes.hpp"
#include "rl/experiments/presets.hpp"

using namespace orthorl;
namespace ag = orthorl::autograd;

struct ReinforceConfig {
  double gamma = 0.99, lr = 1e-3, value_coef = 0.05;
  int episodes_per_update = 8;
};
// Its keys, once: the JSON form, error messages and `train --help` come from this list.
template <typename C, typename F>
  requires std::same_as<std::remove_const_t<C>, ReinforceConfig>
void for_each_key(C& c, F&& f) {
  f("gamma", c.gamma, "discount", rl::KeySource::kOurs);
  f("lr", c.lr, "Adam learning rate", rl::KeySource::kOurs);
  f("episodes_per_update", c.episodes_per_update, "ended episodes per step", rl::KeySource::kOurs);
  f("value_coef", c.value_coef, "weight of the baseline's loss", rl::KeySource::kOurs);
}
void to_json(nlohmann::json& j, const ReinforceConfig& c) { rl::keys_to_json(j, c); }
void from_json(const nlohmann::json& j, ReinforceConfig& c) { rl::keys_from_json(j, c); }
using Experiment = rl::ExperimentConfig<ReinforceConfig>;

// Range checks: an InputError naming the key and what is accepted (exit status 2).
void validate(const Experiment& c) {
  rl::validate(c.run);
  rl::validate(c.network);
  rl::require_discrete_actions(c.run, "REINFORCE");
  const ReinforceConfig& a = c.algo;
  rl::require_config(a.gamma >= 0 && a.gamma <= 1, "gamma must be in [0, 1]");
  rl::require_config(a.lr > 0 && a.value_coef >= 0, "lr must be > 0 and value_coef >= 0");
  rl::require_config(a.episodes_per_update >= 1, "episodes_per_update must be >= 1");
}

// Steps, actions and rewards of one episode, or of the batch (with returns in place of rewards).
struct Episodes {
  std::vector<float> obs, rewards;  // (T, O), (T)
  std::vector<int> actions;         // (T)
  void archive(Archive& ar) { ar("obs", obs)("actions", actions)("rewards", rewards); }
};

class Reinforce : public rl::Agent {
 public:
  static constexpr const char* kName = "reinforce";
  Reinforce(const Experiment& c, uint64_t seed)
      : c_(c),
        envs_(c.run.num_envs, rl::env_factory(c.run), c.run.threads),
        o_(envs_.obs_size()),
        rng_(seed, Rng::kStreamAgent),
        net_(envs_.observation_space(), c.network,
             {{"actor", envs_.action_space().n}, {"critic", 1}}, seed),
        adam_(nn::parameters<float>(net_), nn::AdamConfig{c.algo.lr}),
        running_(envs_.num_envs()) {}

  void start(uint64_t seed) override { envs_.reset(seed); }
  int64_t env_steps() const override { return steps_; }

  void iterate() override {
    const int n = envs_.num_envs();
    const Tensor& p = tape_.value(ag::softmax(tape_, forward(rows(obs_, envs_.obs(), n)).logits));
    actions_.resize(n);
    for (int i = 0; i < n; ++i)
      actions_[i] = rng_.categorical(
          std::vector<double>(p.data() + i * p.cols(), p.data() + (i + 1) * p.cols()));
    envs_.step(actions_);
    steps_ += n;
    for (int i = 0; i < n; ++i) {
      Episodes& e = running_[i];
      e.obs.insert(e.obs.end(), obs_.data() + i * o_, obs_.data() + (i + 1) * o_);
      e.actions.push_back(actions_[i]);
      e.rewards.push_back(float(envs_.rewards()[i]));
      if (envs_.done(i)) finish(i);
    }
    train_episodes_.add_ended(envs_);
    if (batch_episodes_ >= c_.algo.episodes_per_update) update();
  }

  void evaluation_policy(const Tensor& obs, rl::PolicyStep& out) override {
    const Forward f = forward(obs);  // the mode of pi: the most probable action
    rl::argmax_rows(tape_.value(f.logits), out.actions);
    const Tensor& v = tape_.value(f.value);
    out.value.assign(v.data(), v.data() + v.numel());
    out.z = &tape_.value(f.z);
    out.h = &tape_.value(f.h);
  }

  void log(rl::MetricsRow& row) override { train_episodes_.log(row); }

  void archive(Archive& ar) override {
    ar("steps", steps_)("train_episodes", train_episodes_)("net", net_)("adam", adam_);
    ar("rng", rng_)("envs", envs_)("batch", batch_)("batch_episodes", batch_episodes_);
    for (int i = 0; i < envs_.num_envs(); ++i) ar("episode" + std::to_string(i), running_[i]);
  }

 private:
  struct Forward {
    ag::Var logits, value, z, h;
  };
  // The first n observations of obs as (n, O), in dst.
  const Tensor& rows(Tensor& dst, std::span<const float> obs, int n) {
    dst.resize(Shape{n, o_});
    std::copy_n(obs.begin(), int64_t(n) * o_, dst.data());
    return dst;
  }
  Forward forward(const Tensor& obs) {
    tape_.clear();
    const auto f = net_.features(tape_, tape_.leaf(obs));
    return {net_.head(tape_, 0, f.h), net_.head(tape_, 1, f.h), f.z, f.h};
  }

  // Env i's episode ended: its returns, from the end back, go to the batch.
  void finish(int i) {
    Episodes& e = running_[i];
    double g = 0;  // a time limit bootstraps from V(s_T), the final observation
    if (envs_.truncated()[i])
      g = tape_.value(forward(rows(final_obs_, envs_.final_obs().subspan(i * o_), 1)).value)[0];
    for (size_t t = e.rewards.size(); t-- > 0;)
      e.rewards[t] = float(g = e.rewards[t] + c_.algo.gamma * g);
    for (auto [from, to] : {std::pair{&e.obs, &batch_.obs}, {&e.rewards, &batch_.rewards}})
      to->insert(to->end(), from->begin(), from->end());
    batch_.actions.insert(batch_.actions.end(), e.actions.begin(), e.actions.end());
    ++batch_episodes_;
    e = Episodes{};
  }

  // One gradient step on the batch's episodes.
  void update() {
    const int t = int(batch_.actions.size());
    const Tensor returns = Tensor::from_values(Shape{t, 1}, batch_.rewards);
    const Forward f = forward(rows(obs_, batch_.obs, t));
    Tensor advantage = returns;  // G_t - V(s_t), a constant for the policy's gradient
    advantage.array() -= tape_.value(f.value).array();
    const ag::Var logp = ag::gather(tape_, ag::log_softmax(tape_, f.logits), batch_.actions);
    const ag::Var pg = ag::neg(tape_, ag::mean(tape_, ag::mul(tape_, logp, tape_.leaf(advantage))));
    const ag::Var vl = ag::mse(tape_, f.value, tape_.leaf(returns));
    const ag::Var loss = ag::add(tape_, pg, ag::mul_scalar(tape_, vl, c_.algo.value_coef));
    if (!std::isfinite(tape_.value(loss)[0])) throw RunError("reinforce: the loss diverged");
    nn::zero_grad(adam_.params);
    tape_.backward(loss);
    adam_.step();
    batch_ = Episodes{};
    batch_episodes_ = 0;
  }

  const Experiment c_;
  envs::VectorEnv envs_;
  const int o_;
  Rng rng_;
  rl::BottleneckNet net_;
  nn::Adam adam_;
  std::vector<Episodes> running_;  // (N) each env's episode so far
  Episodes batch_;                 // ended episodes, their rewards turned into returns
  int batch_episodes_ = 0;
  autograd::Tape<float> tape_;
  Tensor obs_, final_obs_;
  std::vector<int> actions_;
  rl::TrainEpisodes train_episodes_;
  int64_t steps_ = 0;
};

int main(int argc, char** argv) {
  // The agent's entry and its preset, then the orthorl command with them.
  Experiment preset;
  preset.run.total_timesteps = 500000;
  preset.run.num_evals = 25;
  rl::register_agent(
      rl::agent_entry<Experiment, Reinforce>(),
      {{"cartpole-reinforce", "reinforce",
        "examples/05_reinforce.cpp (chosen there, not the paper's)", preset.to_json()}});
  return cli::run(argc, argv);
}
