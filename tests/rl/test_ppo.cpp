#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>

#include "../autograd/grad_helpers.hpp"
#include "autograd/ops.hpp"
#include "rl/agents/ppo.hpp"
#include "rl/experiments/presets.hpp"
#include "run_compare.hpp"
#include "tensor/atomic_file.hpp"
#include "tensor/gemm.hpp"
#include "tests/scratch.hpp"

using namespace orthorl;
using namespace orthorl::rl;
using orthorl::testing::check_resume_identical;
using orthorl::testing::check_same_run;
using orthorl::testing::column;

namespace {

std::string tmpdir(const std::string& name) {
  return orthorl::testing::scratch_path("ppo_" + name);
}

// The minatar-ppo preset on Breakout, shrunk: 8 envs x 16 steps, 6 iterations, 3 evaluations.
PpoExperiment tiny_config() {
  PpoExperiment c = ppo_defaults("Breakout-MinAtar");
  c.run.num_envs = 8;
  c.algo.num_steps = 16;
  c.algo.num_minibatches = 4;
  c.algo.update_epochs = 2;
  c.run.total_timesteps = 8 * 16 * 6;
  c.run.num_evals = 3;
  c.run.test_envs = 4;
  c.run.checkpoint_every_evals = 1;
  c.network.encoder_width = 64;
  return c;
}

}  // namespace

TEST_CASE("the PPO losses equal their hand-computed values") {
  // Two rows, two actions. Row 0: pi = (0.25, 0.75), a = 1, pi_old(a) = 0.5: ratio 1.5, A = 1,
  // clipped to 1.2: max(-1.5, -1.2) = -1.2. Row 1: pi = (0.5, 0.5), a = 0, pi_old(a) = 0.5 / 0.9:
  // ratio 0.9 inside the clip, A = -2: 1.8. pg = mean(-1.2, 1.8) = 0.3.
  const Tensor64 logits = Tensor64::from_values(Shape{2, 2}, {0, std::log(3.0), 0, 0});
  const Tensor64 old_logprob = column({std::log(0.5), std::log(0.5 / 0.9)});
  const Tensor64 adv = column({1, -2});
  // Values V = (1, 0), V_old = (0.5, 0.1), R = (2, 0.5). Row 0: (V - R)^2 = 1; clipped
  // V = 0.5 + 0.2 = 0.7, (0.7 - 2)^2 = 1.69. Row 1: 0.25; clipped 0.1 - 0.1 = 0, 0.25.
  const Tensor64 values = column({1, 0}), old_value = column({0.5, 0.1}), ret = column({2, 0.5});
  const std::vector<int> action = {1, 0};
  const double h0 = -(0.25 * std::log(0.25) + 0.75 * std::log(0.75)), h1 = std::log(2.0);
  for (bool clip_vloss : {true, false}) {
    CAPTURE(clip_vloss);
    PpoConfig c;
    c.clip_vloss = clip_vloss;
    autograd::Tape<double> t;
    const PpoLoss l = ppo_loss(t, t.leaf(logits), t.leaf(values), old_logprob, adv, old_value,
                               ret, action, c);
    const double value = clip_vloss ? 0.5 * (1.69 + 0.25) / 2 : 0.5 * (1 + 0.25) / 2;
    CHECK(t.value(l.pg)[0] == doctest::Approx(0.3).epsilon(1e-12));
    CHECK(t.value(l.value)[0] == doctest::Approx(value).epsilon(1e-12));
    CHECK(t.value(l.entropy)[0] == doctest::Approx((h0 + h1) / 2).epsilon(1e-12));
    CHECK(t.value(l.loss)[0] ==
          doctest::Approx(0.3 - 0.01 * (h0 + h1) / 2 + 0.5 * value).epsilon(1e-12));
  }
}

TEST_CASE("the PPO loss gradient matches finite differences, clipped and unclipped rows") {
  const int m = 8, a = 3;
  const Tensor64 logits = testing::random_tensor(Shape{m, a}, 1);
  const Tensor64 values = testing::random_tensor(Shape{m, 1}, 2);
  // pi_old(a) = pi(a) e^offset: ratios e^-offset, with offsets away from the clip bounds
  // (ln 1.25 and -ln 1.2), half of them outside; V_old = V - d, |d| away from 0.2 likewise.
  const double offsets[] = {0.05, -0.05, 0.5, -0.5}, shifts[] = {0.05, -0.07, 0.6, -0.5};
  const std::vector<int> action = {0, 1, 2, 0, 1, 2, 0, 1};
  Tensor64 old_logprob(Shape{m, 1}), old_value(Shape{m, 1});
  for (int i = 0; i < m; ++i) {
    double z = 0;
    for (int j = 0; j < a; ++j) z += std::exp(logits[i * a + j]);
    old_logprob[i] = logits[i * a + action[size_t(i)]] - std::log(z) + offsets[i % 4];
    old_value[i] = values[i] - shifts[(i / 2) % 4];
  }
  const Tensor64 adv = testing::random_tensor(Shape{m, 1}, 3, -1, 1, 0.2);
  const Tensor64 ret = testing::random_tensor(Shape{m, 1}, 4, -2, 2);
  for (bool clip_vloss : {true, false}) {
    CAPTURE(clip_vloss);
    PpoConfig c;
    c.clip_vloss = clip_vloss;
    testing::check_gradient(
        [&](autograd::Tape<double>& t, const std::vector<Var>& in) {
          return ppo_loss(t, in[0], in[1], old_logprob, adv, old_value, ret, action, c).loss;
        },
        {logits, values});
  }
}

TEST_CASE("a PPO run gives identical bytes at 1 and 2 threads") {
  PpoExperiment c = tiny_config();
  const std::string a = tmpdir("t1"), b = tmpdir("t2");
  c.run.threads = 1;
  const TrainResult r = train_ppo(c, 3, {a});
  c.run.threads = 2;
  train_ppo(c, 3, {b});
  CHECK(r.status == "finished");
  CHECK(r.metrics.size() == 3);
  check_same_run(a, b);
}

TEST_CASE("a PPO run whose update products are cut into blocks gives identical bytes at 1 and 2 "
          "threads") {
  // The preset's network and 1024-row minibatch (16 envs x 64 steps, one minibatch): the dense
  // layer's products (1024 x 1024 x 256) and the conv's are cut into blocks and, at 2 threads,
  // shared by the team.
  PpoExperiment c = ppo_defaults("Breakout-MinAtar");
  c.run.num_envs = 16;
  c.algo.num_steps = 64;
  c.algo.num_minibatches = 1;
  c.algo.update_epochs = 2;
  c.run.total_timesteps = 16 * 64 * 2;
  c.run.num_evals = 2;
  c.run.test_envs = 4;
  c.run.checkpoint_every_evals = 1;
  REQUIRE(gemm_row_blocks(1024, c.network.encoder_width, 1024) > 1);
  const std::string a = tmpdir("big_t1"), b = tmpdir("big_t2");
  c.run.threads = 1;
  const TrainResult r = train_ppo(c, 4, {a});
  c.run.threads = 2;
  train_ppo(c, 4, {b});
  CHECK(r.status == "finished");
  check_same_run(a, b);
}

TEST_CASE("a stopped and resumed PPO run ends bit-identical to an uninterrupted one") {
  PpoExperiment c = tiny_config();
  const std::string full = tmpdir("full"), cut = tmpdir("cut");
  // Stopped after iteration 3, between evaluations 1 and 2.
  const TrainResult first = check_resume_identical(
      [&](const TrainOptions& o) { return train_ppo(c, 5, o); }, full, cut, 300);
  CHECK(first.env_steps == 384);
}

TEST_CASE("PPO on Breakout-MinAtar with a small budget scores far above the random policy") {
  // 16 envs x 32 steps, 40 iterations, D = 64; the rest is the minatar-ppo preset.
  PpoExperiment c = ppo_defaults("Breakout-MinAtar");
  c.run.num_envs = 16;
  c.algo.num_steps = 32;
  c.algo.num_minibatches = 4;
  c.network.encoder_width = 64;
  c.network.k = 3;
  c.run.total_timesteps = 20480;
  c.run.num_evals = 2;
  c.run.test_envs = 32;
  const TrainResult r = train_ppo(c, 0, {});
  REQUIRE(r.status == "finished");
  // A uniform-random policy averages 0.38 on Breakout-MinAtar (sticky 0.1, minimal actions;
  // tests/data/minatar_random_policy_reference.json), standard deviation 0.65.
  const auto& last = r.metrics.back();
  double train_return = 0;
  for (size_t i = 0; i < r.columns.size(); ++i)
    if (r.columns[i] == "train_return_mean") train_return = last[i];
  CHECK(train_return > 1.2);
  CHECK(r.final_eval_return > 1.5);
}

TEST_CASE("minatar-ppo is registered: train, sweep and report find its agent") {
  const Preset& p = find_preset("minatar-ppo");
  CHECK(p.agent == "ppo");
  CHECK(p.config.at("env") == "Breakout-MinAtar");
  CHECK(p.config.at("env_options") == "");  // MinAtar's defaults: sticky 0.1, minimal actions
  CHECK(p.config.at("num_envs") == 64);
  CHECK(p.config.at("num_steps") == 128);
  CHECK(p.config.at("lr") == 5e-3);
  CHECK(find_preset("freeway-ppo").config.at("env") == "Freeway-MinAtar");
  CHECK(find_preset("seaquest-ppo").agent == "ppo");
  const ResolvedConfig r = resolve_config({"minatar-ppo", "", {"env=Freeway-MinAtar", "k=3"}});
  CHECK(r.agent == "ppo");
  CHECK(r.config.at("env") == "Freeway-MinAtar");
  CHECK_THROWS_WITH_AS(resolve_config({"minatar-ppo", "", {"num_minibatches=7"}}),
                       doctest::Contains("not divisible by num_minibatches = 7"), InputError);
  // Box actions take the Gaussian policy (tests/rl/test_ppo_continuous.cpp), but not
  // epsilon-random evaluation actions.
  CHECK(resolve_config({"minatar-ppo", "", {"env=Pendulum-v1"}}).config.at("env") ==
        "Pendulum-v1");
  CHECK_THROWS_WITH_AS(
      resolve_config({"minatar-ppo", "", {"env=Pendulum-v1", "test_epsilon=0.5"}}),
      doctest::Contains("test_epsilon = 0.5 with the Box(1,) float32 actions of Pendulum-v1"),
      InputError);
}
