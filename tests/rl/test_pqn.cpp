#include <doctest/doctest.h>

#include <cmath>

#include "rl/agents/pqn.hpp"
#include "rl/experiments/presets.hpp"
#include "run_compare.hpp"
#include "tensor/atomic_file.hpp"
#include "tests/scratch.hpp"

using namespace orthorl;
using namespace orthorl::rl;
using orthorl::testing::check_resume_identical;
using orthorl::testing::check_same_run;
using orthorl::testing::last_metric;

namespace {

std::string tmpdir(const std::string& name) {
  return orthorl::testing::scratch_path("pqn_" + name);
}

// The minatar-pqn preset on Breakout, shrunk: 8 envs x 16 steps, 6 iterations, 3 evaluations.
PqnExperiment tiny_config() {
  PqnExperiment c = pqn_defaults("Breakout-MinAtar");
  c.run.num_envs = 8;
  c.algo.num_steps = 16;
  c.algo.num_minibatches = 4;
  c.run.total_timesteps = 8 * 16 * 6;
  c.run.num_evals = 3;
  c.run.test_envs = 4;
  c.run.checkpoint_every_evals = 1;
  c.network.encoder_width = 32;
  c.algo.epsilon_decay = 0.5;
  return c;
}

}  // namespace

TEST_CASE("a PQN run gives identical bytes at 1 and 2 threads") {
  PqnExperiment c = tiny_config();
  const std::string a = tmpdir("t1"), b = tmpdir("t2");
  c.run.threads = 1;
  const TrainResult r = train_pqn(c, 3, {a});
  c.run.threads = 2;
  train_pqn(c, 3, {b});
  CHECK(r.status == "finished");
  CHECK(r.metrics.size() == 3);
  check_same_run(a, b);
}

TEST_CASE("a stopped and resumed PQN run ends bit-identical to an uninterrupted one") {
  PqnExperiment c = tiny_config();
  const std::string full = tmpdir("full"), cut = tmpdir("cut");
  // Stopped after iteration 3, between evaluations 1 and 2.
  const TrainResult first = check_resume_identical(
      [&](const TrainOptions& o) { return train_pqn(c, 5, o); }, full, cut, 300);
  CHECK(first.env_steps == 384);
}

TEST_CASE("PQN's schedules: epsilon by iteration, lr by gradient step, both linear") {
  // 6 iterations of 2 epochs x 4 minibatches = 48 gradient steps; epsilon decays over 3
  // iterations (0.5 of 6) from 1 to 0.05, lr over the 48 steps from 5e-4 to 1e-20.
  PqnExperiment c = tiny_config();
  const TrainResult r = train_pqn(c, 1, {});
  REQUIRE(r.metrics.size() == 3);
  // Rows after iterations 2, 4 and 6: epsilon 1 - 0.95 2 / 3, then 0.05; lr after 16, 32, 48
  // gradient steps.
  size_t eps = 0, lr = 0;
  for (size_t i = 0; i < r.columns.size(); ++i) {
    if (r.columns[i] == "epsilon") eps = i;
    if (r.columns[i] == "lr") lr = i;
  }
  CHECK(r.metrics[0][eps] == doctest::Approx(1 - 0.95 * 2 / 3));
  CHECK(r.metrics[1][eps] == doctest::Approx(0.05));
  CHECK(r.metrics[0][lr] == doctest::Approx(5e-4 * (1 - 16.0 / 48)));
  CHECK(r.metrics[1][lr] == doctest::Approx(5e-4 * (1 - 32.0 / 48)));
  CHECK(r.metrics[2][lr] == doctest::Approx(1e-20));
}

TEST_CASE("PQN on Breakout-MinAtar with a small budget scores far above the random policy") {
  // 32 envs x 32 steps, 80 iterations of 2 epochs x 8 minibatches (128 rows); the rest is the
  // minatar-pqn preset, its schedules scaled to the budget.
  PqnExperiment c = pqn_defaults("Breakout-MinAtar");
  c.run.num_envs = 32;
  c.algo.num_minibatches = 8;
  c.network.k = 3;
  c.run.total_timesteps = 81920;
  c.run.num_evals = 2;
  c.run.test_envs = 32;
  const TrainResult r = train_pqn(c, 0, {});
  REQUIRE(r.status == "finished");
  // A uniform-random policy averages 0.38 on Breakout-MinAtar (sticky 0.1, minimal actions;
  // tests/data/minatar_random_policy_reference.json), standard deviation 0.65. Seeds 0, 1 and 2
  // of this budget end at train returns 3.55, 2.18, 2.22 and eval returns 4.38, 3.41, 2.78.
  CHECK(last_metric(r, "train_return_mean") > 1.5);
  CHECK(r.final_eval_return > 2.0);
}

TEST_CASE("minatar-pqn is registered: train, sweep and report find its agent") {
  const Preset& p = find_preset("minatar-pqn");
  CHECK(p.agent == "pqn");
  CHECK(p.config.at("env") == "Breakout-MinAtar");
  CHECK(p.config.at("env_options") == "");
  CHECK(p.config.at("num_envs") == 128);
  CHECK(p.config.at("num_steps") == 32);
  CHECK(p.config.at("num_epochs") == 2);
  CHECK(p.config.at("num_minibatches") == 32);
  CHECK(p.config.at("lambda") == 0.65);
  CHECK(p.config.at("lr") == 5e-4);
  CHECK(p.config.at("max_grad_norm") == 10);
  CHECK(p.config.at("encoder_width") == 128);
  CHECK(p.config.at("encoder_layer_norm") == true);
  CHECK(find_preset("asterix-pqn").config.at("env") == "Asterix-MinAtar");
  const ResolvedConfig r = resolve_config({"minatar-pqn", "", {"env=Freeway-MinAtar", "k=3"}});
  CHECK(r.agent == "pqn");
  CHECK(r.config.at("env") == "Freeway-MinAtar");
  CHECK_THROWS_WITH_AS(resolve_config({"minatar-pqn", "", {"num_minibatches=7"}}),
                       doctest::Contains("not divisible by num_minibatches = 7"), InputError);
  CHECK_THROWS_WITH_AS(resolve_config({"minatar-pqn", "", {"lambda=1.5"}}),
                       doctest::Contains("lambda must be in [0, 1], got 1.5"), InputError);
  CHECK_THROWS_WITH_AS(resolve_config({"minatar-pqn", "", {"env=Pendulum-v1"}}),
                       doctest::Contains("discrete action space"), InputError);
}
