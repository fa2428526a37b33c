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

TEST_CASE("a sweep's --grid runs every combination of its values, each setting in its variant") {
  SweepSpec spec;
  spec.presets = {"cartpole-dqn"};
  spec.ks = {"none", "2"};
  spec.seeds = 1;
  spec.out = "sweep";
  spec.grid = {parse_grid_axis("lr=1e-4,2.5e-4"), parse_grid_axis("gamma=0.9,0.99")};
  std::vector<std::string> variants;
  const std::vector<SweepRun> runs = plan_sweep(spec);
  for (const SweepRun& r : runs) variants.push_back(r.variant);
  CHECK(variants == std::vector<std::string>{
                        "none+lr=1e-4+gamma=0.9", "fixed-k2+lr=1e-4+gamma=0.9",
                        "none+lr=1e-4+gamma=0.99", "fixed-k2+lr=1e-4+gamma=0.99",
                        "none+lr=2.5e-4+gamma=0.9", "fixed-k2+lr=2.5e-4+gamma=0.9",
                        "none+lr=2.5e-4+gamma=0.99", "fixed-k2+lr=2.5e-4+gamma=0.99"});
  CHECK(runs[1].setting == "lr=1e-4+gamma=0.9");
  CHECK(runs[1].dir == "sweep/CartPole-v1/fixed-k2+lr=1e-4+gamma=0.9/seed0");
  // Its command sets each value.
  const auto& argv = runs[7].argv;
  const auto set = [&](const std::string& kv) {
    for (size_t i = 0; i + 1 < argv.size(); ++i)
      if (argv[i] == "--set" && argv[i + 1] == kv) return true;
    return false;
  };
  CHECK(set("lr=2.5e-4"));
  CHECK(set("gamma=0.99"));
}

TEST_CASE("a --grid that cannot run is refused, naming what is accepted") {
  using orthorl::InputError;
  CHECK_THROWS_WITH_AS(parse_grid_axis("lr"), doctest::Contains("accepted: key=v1,v2"),
                       InputError);
  CHECK_THROWS_WITH_AS(parse_grid_axis("lr=1e-4,,2e-4"), doctest::Contains("non-empty"),
                       InputError);
  CHECK_THROWS_WITH_AS(parse_grid_axis("lr=1e-4,1e-4"), doctest::Contains("twice"), InputError);
  SweepSpec spec;
  spec.presets = {"cartpole-dqn"};
  spec.ks = {"2"};
  spec.seeds = 1;
  spec.out = "sweep";
  spec.grid = {parse_grid_axis("k=1,2")};
  CHECK_THROWS_WITH_AS(plan_sweep(spec), doctest::Contains("use --k"), InputError);
  spec.grid = {parse_grid_axis("lr=1e-4,2e-4")};
  spec.overrides = {"lr=1e-3"};
  CHECK_THROWS_WITH_AS(plan_sweep(spec), doctest::Contains("both in --grid and in --set"),
                       InputError);
  spec.overrides = {};
  spec.grid = {parse_grid_axis("learning_rat=1e-4,2e-4")};
  CHECK_THROWS_WITH_AS(plan_sweep(spec), doctest::Contains("learning_rat"), InputError);
  spec.grid = {parse_grid_axis("lr=fast")};
  CHECK_THROWS_WITH_AS(plan_sweep(spec), doctest::Contains("fast"), InputError);
}

TEST_CASE("a sweep over several --init draws each orthonormal B, a non-qr one as a setting") {
  SweepSpec spec;
  spec.presets = {"cartpole-dqn"};
  spec.ks = {"none", "2"};
  spec.seeds = 1;
  spec.projections = {"fixed", "gaussian"};
  spec.projection_inits = {"qr", "svd", "polar"};
  spec.out = "sweep";
  spec.grid = {parse_grid_axis("lr=1e-4")};
  std::vector<std::string> variants;
  const std::vector<SweepRun> runs = plan_sweep(spec);
  for (const SweepRun& r : runs) variants.push_back(r.variant);
  CHECK(variants == std::vector<std::string>{
                        "none+lr=1e-4", "fixed-k2+lr=1e-4", "fixed-k2+lr=1e-4+projection_init=svd",
                        "fixed-k2+lr=1e-4+projection_init=polar", "gaussian-k2+lr=1e-4"});
  const auto init_of = [](const SweepRun& r) {
    for (size_t i = 0; i + 1 < r.argv.size(); ++i)
      if (r.argv[i] == "--init") return r.argv[i + 1];
    return std::string("(none)");
  };
  CHECK(init_of(runs[0]) == "qr");
  CHECK(init_of(runs[1]) == "qr");
  CHECK(init_of(runs[2]) == "svd");
  CHECK(runs[2].setting == "lr=1e-4+projection_init=svd");
  CHECK(init_of(runs[3]) == "polar");
  CHECK(init_of(runs[4]) == "qr");

  spec.projection_inits = {"qr", "cholesky"};
  CHECK_THROWS_WITH_AS(plan_sweep(spec), doctest::Contains("accepted: qr, svd, polar"),
                       orthorl::InputError);
  spec.projection_inits = {"svd", "svd"};
  CHECK_THROWS_WITH_AS(plan_sweep(spec), doctest::Contains("'svd' twice"), orthorl::InputError);
  spec.projection_inits = {};
  CHECK_THROWS_AS(plan_sweep(spec), orthorl::InputError);
  spec.projections = {"gaussian"};
  spec.projection_inits = {"svd"};
  CHECK_THROWS_WITH_AS(plan_sweep(spec), doctest::Contains("no effect with --projection gaussian"),
                       orthorl::InputError);
}
