// The sweep's plan: each run's env and directory are those of the config the run resolves to.
#include <doctest/doctest.h>

#include "rl/experiments/sweep.hpp"
#include "tensor/error.hpp"

using namespace orthorl::rl;

TEST_CASE("a sweep files each run under the env it trains on, --set env=... included") {
  SweepSpec spec;
  spec.presets = {"cartpole-dqn"};
  spec.ks = {"none", "2"};
  spec.seeds = 2;
  spec.out = "sweep";
  const std::vector<SweepRun> preset_env = plan_sweep(spec);
  REQUIRE(preset_env.size() == 4);
  for (const SweepRun& r : preset_env) CHECK(r.env == "CartPole-v1");

  spec.overrides = {"env=Acrobot-v1"};
  const std::vector<SweepRun> runs = plan_sweep(spec);
  REQUIRE(runs.size() == 4);
  for (const SweepRun& r : runs) {
    CAPTURE(r.dir);
    CHECK(r.env == "Acrobot-v1");
    CHECK(r.dir.find("/Acrobot-v1/") != std::string::npos);
  }
}

TEST_CASE("a sweep takes several projection modes, the baseline once") {
  SweepSpec spec;
  spec.presets = {"cartpole-dqn"};
  spec.ks = {"none", "2", "4"};
  spec.seeds = 1;
  spec.projections = {"fixed", "gaussian", "trainable"};
  spec.out = "sweep";
  std::vector<std::string> variants;
  for (const SweepRun& r : plan_sweep(spec)) variants.push_back(r.variant);
  CHECK(variants == std::vector<std::string>{"none", "fixed-k2", "gaussian-k2", "trainable-k2",
                                             "fixed-k4", "gaussian-k4", "trainable-k4"});
  spec.projections = {"fixed", "none"};
  CHECK_THROWS_WITH_AS(plan_sweep(spec), doctest::Contains("--projection none"),
                       orthorl::InputError);
  spec.projections = {"fixed", "orthogonal"};
  CHECK_THROWS_WITH_AS(plan_sweep(spec), doctest::Contains("accepted: none, fixed, trainable"),
                       orthorl::InputError);
}
