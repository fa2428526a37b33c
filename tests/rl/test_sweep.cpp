// The sweep's plan: each run's env and directory are those of the config the run resolves to.
#include <doctest/doctest.h>

#include "rl/experiments/sweep.hpp"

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
