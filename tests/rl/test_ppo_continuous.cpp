// Continuous PPO: the Gaussian objective, and the agent on MuJoCo's HalfCheetah-v4.
#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "../autograd/grad_helpers.hpp"
#include "autograd/ops.hpp"
#include "envs/mujoco/mujoco_env.hpp"
#include "rl/agents/ppo.hpp"
#include "rl/experiments/presets.hpp"
#include "run_compare.hpp"
#include "tensor/atomic_file.hpp"
#include "tests/scratch.hpp"

using namespace orthorl;
using namespace orthorl::rl;
using orthorl::testing::check_resume_identical;
using orthorl::testing::check_same_run;
using orthorl::testing::column;
using orthorl::testing::last_metric;
using orthorl::testing::state_without_wall;

namespace {

std::string tmpdir(const std::string& name) {
  return orthorl::testing::scratch_path("ppo_continuous_" + name);
}

// The halfcheetah-ppo preset, shrunk: 4 envs x 8 steps, 4 iterations, 2 evaluations of 2
// episodes, a narrow network.
PpoExperiment tiny_config() {
  PpoExperiment c = ppo_mujoco_defaults("HalfCheetah-v4");
  c.run.num_envs = 4;
  c.algo.num_steps = 8;
  c.algo.num_minibatches = 4;
  c.algo.update_epochs = 2;
  c.run.total_timesteps = 4 * 8 * 4;
  c.run.num_evals = 2;
  c.run.test_envs = 2;
  c.run.checkpoint_every_evals = 1;
  c.network.encoder_width = 32;
  c.network.head_width = 16;
  c.network.k = 4;
  return c;
}

}  // namespace

TEST_CASE("the Gaussian PPO losses equal their hand-computed values") {
  // One row, one action element: mean 0, log_std 0, the sample 1: log pi = -0.5 - 0.5 log 2 pi.
  // pi_old(a) = pi(a) / 1.5: ratio 1.5, A = 1, clipped (clip 0.3) to 1.3: pg = -1.3.
  const double log_2pi = std::log(2 * std::numbers::pi);
  const Tensor64 mean = Tensor64::from_values(Shape{1, 1}, {0});
  const Tensor64 log_std = Tensor64::from_values(Shape{1, 1}, {0});
  const Tensor64 action = Tensor64::from_values(Shape{1, 1}, {1});
  const Tensor64 old_logprob = column({-0.5 - 0.5 * log_2pi - std::log(1.5)});
  const Tensor64 adv = column({1}), values = column({1}), old_value = column({1}),
                 ret = column({3});
  PpoConfig c;
  c.clip_coef = 0.3;
  c.ent_coef = 1e-3;
  autograd::Tape<double> t;
  const PpoLoss l = ppo_loss(t, t.leaf(mean), t.leaf(log_std), t.leaf(values), old_logprob, adv,
                             old_value, ret, action, c);
  const double entropy = 0.5 * (1 + log_2pi), value = 0.5 * 4;  // 0.5 (V - R)^2
  CHECK(t.value(l.pg)[0] == doctest::Approx(-1.3).epsilon(1e-12));
  CHECK(t.value(l.entropy)[0] == doctest::Approx(entropy).epsilon(1e-12));
  CHECK(t.value(l.value)[0] == doctest::Approx(value).epsilon(1e-12));
  CHECK(t.value(l.loss)[0] == doctest::Approx(-1.3 - 1e-3 * entropy + 0.5 * value).epsilon(1e-12));
}

TEST_CASE("the Gaussian PPO loss gradient matches finite differences") {
  const int m = 6, a = 2;
  const Tensor64 mean = testing::random_tensor(Shape{m, a}, 11);
  const Tensor64 log_std = testing::random_tensor(Shape{1, a}, 12, -0.5, 0.5);
  const Tensor64 values = testing::random_tensor(Shape{m, 1}, 13);
  const Tensor64 action = testing::random_tensor(Shape{m, a}, 14, -2, 2);
  // Old log-probabilities a little off the current ones, so that ratios are near 1 but inside
  // the clip (0.2), away from its kinks; the advantages and returns random.
  Tensor64 old_logprob(Shape{m, 1});
  {
    autograd::Tape<double> t;
    const Tensor64& lp =
        t.value(autograd::gaussian_log_prob(t, t.leaf(mean), t.leaf(log_std), action));
    for (int i = 0; i < m; ++i) old_logprob[i] = lp[i] + (i % 2 ? 0.05 : -0.05);
  }
  const Tensor64 old_value = testing::random_tensor(Shape{m, 1}, 15, -0.1, 0.1);
  Tensor64 shifted = values;
  for (int i = 0; i < m; ++i) shifted[i] = old_value[i] + (i % 2 ? 0.05 : -0.05);
  const Tensor64 adv = testing::random_tensor(Shape{m, 1}, 16, -1, 1, 0.2);
  const Tensor64 ret = testing::random_tensor(Shape{m, 1}, 17, -2, 2);
  PpoConfig c;
  c.ent_coef = 0.01;
  testing::check_gradient(
      [&](autograd::Tape<double>& t, const std::vector<Var>& in) {
        return ppo_loss(t, in[0], in[1], in[2], old_logprob, adv, old_value, ret, action, c).loss;
      },
      {mean, log_std, shifted});
}

TEST_CASE("a continuous PPO run gives identical bytes at 1 and 2 threads") {
  PpoExperiment c = tiny_config();
  const std::string a = tmpdir("t1"), b = tmpdir("t2");
  c.run.threads = 1;
  const TrainResult r = train_ppo(c, 3, {a});
  c.run.threads = 2;
  train_ppo(c, 3, {b});
  CHECK(r.status == "finished");
  CHECK(r.metrics.size() == 2);
  CHECK(last_metric(r, "unstable_steps") == 0);
  CHECK(last_metric(r, "action_std") > 0.5);
  check_same_run(a, b);
  // The checkpoint holds the Gaussian's log_std and the observation normaliser.
  const std::string state = state_without_wall(a);
  CHECK(state.find("agent/net/actor.log_std=") != std::string::npos);
  CHECK(state.find("agent/obs_norm/mean=") != std::string::npos);
}

TEST_CASE("a stopped and resumed continuous PPO run ends bit-identical to an uninterrupted one") {
  PpoExperiment c = tiny_config();
  const std::string full = tmpdir("full"), cut = tmpdir("cut");
  // Stopped at the end of iteration 2, half-way.
  check_resume_identical([&](const TrainOptions& o) { return train_ppo(c, 5, o); }, full, cut, 40);
}

TEST_CASE("an unstable MuJoCo step is counted, dropped from the update, and training goes on") {
  PpoExperiment c = tiny_config();
  PpoAgent agent(c, 7);
  agent.start(7);
  // A NaN velocity in training env 2: MuJoCo resets that simulation inside the next step.
  auto& env = dynamic_cast<envs::MujocoEnv&>(agent.training_envs().env(2));
  env.data().qvel[0] = std::numeric_limits<double>::quiet_NaN();
  agent.iterate();
  MetricsRow row;
  agent.log(row);
  CHECK(row.at("unstable_steps") == 1);
  CHECK(std::isfinite(row.at("pg_loss")));
  CHECK(std::isfinite(row.at("value_loss")));
  CHECK(row.at("train_episodes") == 1);  // the unstable episode ended (truncated)
  // The next row counts afresh.
  agent.iterate();
  MetricsRow next;
  agent.log(next);
  CHECK(next.at("unstable_steps") == 0);
}

TEST_CASE("continuous PPO on HalfCheetah-v4 with a small budget runs far better than random") {
  // 16 envs x 20 steps, 8 minibatches of 40 rows, D = 64, heads 64 wide, k = 8, 102,400 steps;
  // the rest is the halfcheetah-ppo preset. The uniform-random policy's return is -344.8 +- 10.2
  // (docs/results/environments.md), and so is this policy's at the start (its std is 1).
  PpoExperiment c = ppo_mujoco_defaults("HalfCheetah-v4");
  c.run.num_envs = 16;
  c.algo.num_minibatches = 8;
  c.network.encoder_width = 64;
  c.network.head_width = 64;
  c.network.k = 8;
  c.run.total_timesteps = 102'400;
  c.run.num_evals = 5;
  c.run.test_envs = 2;
  const TrainResult r = train_ppo(c, 0, {});
  REQUIRE(r.metrics.size() == 5);
  double first = 0;
  for (size_t i = 0; i < r.columns.size(); ++i)
    if (r.columns[i] == "train_return_mean") first = r.metrics.front()[i];
  // The training episodes of the last fifth of the run (the stochastic policy's returns).
  CHECK(first < -200);
  CHECK(last_metric(r, "train_return_mean") > 0);
}

TEST_CASE("the MuJoCo PPO presets are registered, and PPO refuses what it cannot run") {
  for (const char* name : {"mujoco-ppo", "halfcheetah-ppo", "hopper-ppo", "walker2d-ppo"}) {
    CAPTURE(name);
    const Preset& p = find_preset(name);
    CHECK(p.agent == "ppo");
    CHECK(p.config.at("num_steps") == 20);
    CHECK(p.config.at("update_epochs") == 8);
    CHECK(p.config.at("num_minibatches") == 32);
    CHECK(p.config.at("gamma") == 0.95);
    CHECK(p.config.at("clip_coef") == 0.3);
    CHECK(p.config.at("ent_coef") == 1e-3);
    CHECK(p.config.at("norm_obs") == true);
    CHECK(p.config.at("activation") == "tanh");
    CHECK(p.config.at("encoder_width") == 256);
    CHECK(p.config.at("head_width") == 128);
    CHECK(p.config.at("head_hidden_layers") == 2);
    CHECK(resolve_config({name, "", {}}).agent == "ppo");
  }
  CHECK(find_preset("hopper-ppo").config.at("env") == "Hopper-v4");
  CHECK(find_preset("walker2d-ppo").config.at("env") == "Walker2d-v4");
  CHECK(find_preset("mujoco-ppo").config.at("env") == "HalfCheetah-v4");
  // Epsilon-random evaluation actions exist for Discrete actions only.
  CHECK_THROWS_WITH_AS(resolve_config({"halfcheetah-ppo", "", {"test_epsilon=0.1"}}),
                       doctest::Contains("accepted: 0 (epsilon-random evaluation actions are "
                                         "Discrete only)"),
                       InputError);
  CHECK_THROWS_WITH_AS(resolve_config({"halfcheetah-ppo", "", {"reward_scaling=0"}}),
                       doctest::Contains("reward_scaling must be finite and > 0"), InputError);
  // A Box env of classic control runs too.
  CHECK(resolve_config({"halfcheetah-ppo", "", {"env=Pendulum-v1"}}).config.at("env") ==
        "Pendulum-v1");
}

TEST_CASE("reacher-ppo is the table's Reacher column on Gymnasium's Reacher-v4, k at 6") {
  const Preset& p = find_preset("reacher-ppo");
  CHECK(p.agent == "ppo");
  CHECK(p.config.at("env") == "Reacher-v4");
  CHECK(p.config.at("env_options") == "");  // Gymnasium's task: action repeat 1, 50 steps
  CHECK(p.config.at("num_steps") == 50);
  CHECK(p.config.at("update_epochs") == 8);
  CHECK(p.config.at("num_minibatches") == 32);
  CHECK(p.config.at("gamma") == 0.95);
  CHECK(p.config.at("ent_coef") == 1e-3);
  CHECK(p.config.at("reward_scaling") == 5.0);
  CHECK(p.config.at("k") == 6);
  CHECK(p.config.at("num_envs") == 64);
  CHECK(p.config.at("total_timesteps") == 1'000'000);
  CHECK(p.config.at("activation") == "tanh");
  CHECK(resolve_config({"reacher-ppo", "", {}}).agent == "ppo");
  // The table's own protocol is one override away; a bad MuJoCo option is bad input.
  CHECK(resolve_config({"reacher-ppo", "", {"env_options=action_repeat=4;max_episode_steps=1000"}})
            .config.at("env_options") == "action_repeat=4;max_episode_steps=1000");
  CHECK_THROWS_WITH_AS(resolve_config({"reacher-ppo", "", {"env_options=action_repeat=0"}}),
                       doctest::Contains("expected a whole number of repeats >= 1"), InputError);
}
