// Example 5, write your own agent: REINFORCE with a learned baseline (Williams 1992) on the
// shared run machinery. This program is the orthorl command with one more agent registered,
// so train, sweep and report run it as they run DQN:
//   05_reinforce train --preset cartpole-reinforce --k 2 --seed 0 --out runs/rf
// One iteration: sample an action in every env from the policy, step, and keep each episode's
// (s, a, r); at an episode's end, its returns G_t = r_t + gamma G_{t+1} (a time limit
// bootstraps from V of the final observation; a terminal state does not). Every
// `episodes_per_update` episodes, one gradient step on
//   L = -mean_t log pi(a_t | s_t) (G_t - V(s_t)) + value_coef mean_t (V(s_t) - G_t)^2,
// with V held constant inside the advantage. Shapes: N envs, O observation, A actions, T steps.
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "autograd/ops.hpp"
#include "cli/app.hpp"
#include "nn/optim.hpp"
#include "rl/core/network.hpp"
#include "rl/experiments/presets.hpp"

using namespace orthorl;
using autograd::Var;

struct ReinforceConfig {
  double gamma = 0.99;
  double lr = 1e-3;
  int episodes_per_update = 8;
  double value_coef = 0.05;
};
// Its keys, once: the JSON form, error messages and `train --help` come from this list.
template <typename C, typename F>
  requires std::same_as<std::remove_const_t<C>, ReinforceConfig>
void for_each_key(C& c, F&& f) {
  using enum rl::KeySource;
  f("gamma", c.gamma, "discount", kOurs);
  f("lr", c.lr, "Adam learning rate", kOurs);
  f("episodes_per_update", c.episodes_per_update, "finished episodes per gradient step", kOurs);
  f("value_coef", c.value_coef, "weight of the baseline's loss", kOurs);
}
void to_json(nlohmann::json& j, const ReinforceConfig& c) { rl::keys_to_json(j, c); }
void from_json(const nlohmann::json& j, ReinforceConfig& c) { rl::keys_from_json(j, c); }
using Experiment = rl::ExperimentConfig<ReinforceConfig>;

// One env's episode so far: observations (T, O), actions and rewards (T).
struct Episode {
  std::vector<float> obs, rewards;
  std::vector<int> actions;
  void archive(Archive& ar) { ar("obs", obs)("actions", actions)("rewards", rewards); }
};

class Reinforce : public rl::Agent {
 public:
  Reinforce(const Experiment& c, uint64_t seed)
      : c_(c),
        envs_(c.run.num_envs, rl::env_factory(c.run), c.run.threads),
        o_(envs_.obs_size()),
        init_rng_(seed, Rng::kStreamInit),
        projection_rng_(seed, Rng::kStreamProjection),
        rng_(seed, Rng::kStreamAgent),
        net_(envs_.observation_space(), c.network, {{"actor", discrete_actions()}, {"critic", 1}},
             init_rng_, projection_rng_),
        adam_(nn::parameters<float>(net_), nn::AdamConfig{c.algo.lr}),
        episodes_(envs_.num_envs()) {}

  void start(uint64_t seed) override { envs_.reset(seed); }
  int64_t env_steps() const override { return steps_; }

  void iterate() override {
    // Act: a ~ pi(. | s) = softmax(actor(h)) in every env.
    const int n = envs_.num_envs();
    obs_.resize(Shape{n, o_});
    std::copy(envs_.obs().begin(), envs_.obs().end(), obs_.data());
    tape_.clear();
    const Tensor& p = tape_.value(autograd::softmax(tape_, policy(obs_).logits));
    actions_.resize(n);
    for (int i = 0; i < n; ++i) {
      const std::vector<double> w(p.data() + i * p.cols(), p.data() + (i + 1) * p.cols());
      actions_[i] = rng_.categorical(w);
    }
    envs_.step(actions_);
    steps_ += n;
    // Keep (s, a, r); an episode that ended becomes returns in the batch.
    for (int i = 0; i < n; ++i) {
      Episode& e = episodes_[i];
      e.obs.insert(e.obs.end(), obs_.data() + i * o_, obs_.data() + (i + 1) * o_);
      e.actions.push_back(actions_[i]);
      e.rewards.push_back(float(envs_.rewards()[i]));
      if (envs_.done(i)) finish(i);
    }
    if (batch_episodes_ >= c_.algo.episodes_per_update) update();
  }

  void evaluation_policy(const Tensor& obs, rl::PolicyStep& out) override {
    tape_.clear();  // the mode of pi: the most probable action
    const Forward f = policy(obs);
    const Tensor& l = tape_.value(f.logits);
    out.actions.resize(l.rows());
    for (int i = 0; i < l.rows(); ++i)
      out.actions[i] =
          int(std::max_element(l.data() + i * l.cols(), l.data() + (i + 1) * l.cols()) -
              (l.data() + i * l.cols()));
    out.z = &tape_.value(f.z);
    out.h = &tape_.value(f.h);
  }

  void log(rl::MetricsRow& row) override {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    row.set("train_return_mean", returns_n_ ? returns_sum_ / double(returns_n_) : nan);
    row.set("train_episodes", double(returns_n_));
    row.set("loss", updates_ ? loss_sum_ / double(updates_) : nan);
    returns_sum_ = loss_sum_ = 0;
    returns_n_ = updates_ = 0;
  }

  void archive(Archive& ar) override {
    ar("steps", steps_)("returns_sum", returns_sum_)("returns_n", returns_n_)("loss_sum",
                                                                              loss_sum_);
    ar("updates", updates_)("net", net_)("adam", adam_)("rng", rng_)("envs", envs_);
    for (int i = 0; i < envs_.num_envs(); ++i) ar("episode" + std::to_string(i), episodes_[i]);
    ar("batch", batch_)("batch_returns", batch_returns_)("batch_episodes", batch_episodes_);
  }

 private:
  struct Forward {
    Var logits, value, z, h;
  };
  int discrete_actions() const {
    if (envs_.action_space().kind != envs::Space::Kind::kDiscrete)
      throw InputError("reinforce: env " + c_.run.env + " has " + envs_.action_space().str() +
                       " actions; accepted: an env with a discrete action space");
    return envs_.action_space().n;
  }
  Forward policy(const Tensor& obs) {
    const auto f = net_.features(tape_, tape_.leaf(obs));
    return {net_.head(tape_, 0, f.h), net_.head(tape_, 1, f.h), f.z, f.h};
  }

  // Env i's episode ended: its returns, backwards from the end, go to the batch.
  void finish(int i) {
    Episode& e = episodes_[i];
    double g = 0;
    if (envs_.truncated()[i]) {  // bootstrap from V(s_T), the final observation
      final_obs_.resize(Shape{1, o_});
      std::copy_n(envs_.final_obs().data() + i * o_, o_, final_obs_.data());
      tape_.clear();
      g = tape_.value(policy(final_obs_).value)[0];
    }
    const size_t t0 = batch_returns_.size();
    batch_returns_.resize(t0 + e.rewards.size());
    for (size_t t = e.rewards.size(); t-- > 0;)
      batch_returns_[t0 + t] = float(g = e.rewards[t] + c_.algo.gamma * g);
    batch_.obs.insert(batch_.obs.end(), e.obs.begin(), e.obs.end());
    batch_.actions.insert(batch_.actions.end(), e.actions.begin(), e.actions.end());
    returns_sum_ += envs_.episode_return()[i];
    ++returns_n_;
    ++batch_episodes_;
    e = Episode{};
  }

  // One gradient step on the batch's episodes.
  void update() {
    const int t = int(batch_returns_.size());
    obs_.resize(Shape{t, o_});
    std::copy(batch_.obs.begin(), batch_.obs.end(), obs_.data());
    returns_ = Tensor::from_values(Shape{t, 1}, batch_returns_);
    tape_.clear();
    const Forward f = policy(obs_);
    advantage_ = returns_;  // G_t - V(s_t), a constant for the policy's gradient
    advantage_.array() -= tape_.value(f.value).array();
    const Var logp =
        autograd::gather(tape_, autograd::log_softmax(tape_, f.logits), batch_.actions);
    const Var pg = autograd::neg(
        tape_, autograd::mean(tape_, autograd::mul(tape_, logp, tape_.leaf(advantage_))));
    const Var vl = autograd::mse(tape_, f.value, tape_.leaf(returns_));
    const Var loss = autograd::add(tape_, pg, autograd::mul_scalar(tape_, vl, c_.algo.value_coef));
    if (!std::isfinite(tape_.value(loss)[0])) throw RunError("reinforce: the loss diverged");
    nn::zero_grad(adam_.params);
    tape_.backward(loss);
    adam_.step();
    loss_sum_ += tape_.value(loss)[0];
    ++updates_;
    batch_ = Episode{};
    batch_returns_.clear();
    batch_episodes_ = 0;
  }

  const Experiment c_;
  envs::VectorEnv envs_;
  const int o_;
  Rng init_rng_, projection_rng_, rng_;
  rl::BottleneckNet net_;
  nn::Adam adam_;
  std::vector<Episode> episodes_;  // (N) the running episodes
  Episode batch_;                  // finished episodes' (s, a), with their returns beside
  std::vector<float> batch_returns_;
  int batch_episodes_ = 0;
  autograd::Tape<float> tape_;
  Tensor obs_, final_obs_, returns_, advantage_;
  std::vector<int> actions_;
  int64_t steps_ = 0, returns_n_ = 0, updates_ = 0;
  double returns_sum_ = 0, loss_sum_ = 0;
};

// Range checks (InputError naming what is accepted), and what would keep a run from learning.
void validate(const Experiment& c) {
  rl::validate(c.run);
  rl::validate(c.network);
  const ReinforceConfig& a = c.algo;
  auto require = [](bool ok, const char* key, double v, const char* accepted) {
    if (!ok)
      throw InputError(std::string("config: ") + key + " is " + rl::format_number(v) +
                       "; accepted: " + accepted);
  };
  require(a.gamma >= 0 && a.gamma <= 1, "gamma", a.gamma, "[0, 1]");
  require(a.lr > 0, "lr", a.lr, "> 0");
  require(a.episodes_per_update >= 1, "episodes_per_update", a.episodes_per_update, ">= 1");
  require(a.value_coef >= 0, "value_coef", a.value_coef, ">= 0");
}
std::vector<std::string> learning_warnings(const Experiment&) { return {}; }

// Training on the shared Run, and the agent read back from a run directory (for eval).
rl::RunSpec run_spec(const Experiment& c, uint64_t seed) {
  return {"reinforce", c.to_json(), seed, c.run, c.network, {}};
}
rl::TrainResult train(const Experiment& c, uint64_t seed, const rl::TrainOptions& options) {
  validate(c);
  Reinforce agent(c, seed);  // first: an env it refuses leaves the run directory alone
  rl::Run run(run_spec(c, seed), options);
  return run.train(agent);
}
rl::SavedAgent restore(const Experiment& c, uint64_t seed, const std::string& run_dir) {
  validate(c);
  return rl::restore_agent(run_spec(c, seed), std::make_unique<Reinforce>(c, seed), run_dir);
}

int main(int argc, char** argv) {
  // The agent's entry and its preset, then the orthorl command with them.
  Experiment preset;
  preset.run.total_timesteps = 500000;
  preset.run.num_evals = 25;
  rl::register_agent(rl::agent_entry<Experiment, train, restore>("reinforce"),
                     {{"cartpole-reinforce", "reinforce",
                       "examples/05_reinforce.cpp (chosen there, not the paper's)",
                       preset.to_json()}});
  return cli::run(argc, argv);
}
