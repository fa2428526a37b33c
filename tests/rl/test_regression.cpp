// What training computes must not change: three full-budget DQN runs against the files their
// configs wrote before (tests/data/regression/README.md), every column but the wall-clock ones.
// float32 arithmetic rounds differently with other SIMD widths, GEMM kernels and optimisation
// levels, so the data is kept per (instruction set, GEMM backend) of a Release build, and
// tools/record_regression.sh records it for a new one. Other builds (debug, sanitizers) and a
// machine without data of its own say so and compare nothing.
#include <doctest/doctest.h>

#include <filesystem>

#include "rl/experiments/presets.hpp"
#include "run_compare.hpp"
#include "tensor/atomic_file.hpp"
#include "tensor/gemm.hpp"
#include "tests/scratch.hpp"

using namespace orthorl;
using namespace orthorl::rl;

namespace {

// The build's key: its widest SIMD and its GEMM backend (tools/record_regression.sh); empty for
// a build that is not optimised as Release is.
std::string build_key() {
#ifndef NDEBUG
  return "";
#endif
#if defined(__AVX512F__)
  const std::string simd = "avx512";
#elif defined(__AVX2__)
  const std::string simd = "avx2";
#else
  const std::string simd = "sse";
#endif
  return simd + (std::string(gemm_backend()) == "Eigen" ? "-eigen" : "-orthorl");
}

void check_unchanged(const std::string& name, const std::string& preset,
                     const std::vector<std::string>& overrides) {
  const std::string key = build_key();
  const std::string data = std::string(ORTHORL_TEST_DATA) + "/regression/" + key + "/" + name;
  if (key.empty() || !std::filesystem::exists(data)) {
    MESSAGE("no regression data for this build (" << (key.empty() ? "not Release" : key)
            << "): not compared; tools/record_regression.sh records it");
    return;
  }
  const std::string dir = orthorl::testing::scratch_path("regression_" + name);
  const ResolvedConfig c = resolve_config({preset, "", overrides});
  find_agent(c.agent).train(c.config, 0, TrainOptions{dir});
  CHECK(testing::metrics_without_wall(dir) == testing::metrics_without_wall(data));
  CHECK(read_file(dir + "/eval_episodes.csv") == read_file(data + "/eval_episodes.csv"));
}

}  // namespace

TEST_CASE("DQN on CartPole at k = 2 computes what it computed before, byte for byte") {
  check_unchanged("cp-k2", "cartpole-dqn", {"k=2"});
}

TEST_CASE("the CartPole baseline (projection none) computes what it computed before") {
  check_unchanged("cp-none", "cartpole-dqn", {"projection=none"});
}

TEST_CASE("DQN on Acrobot at k = 2 computes what it computed before, byte for byte") {
  check_unchanged("ac-k2", "acrobot-dqn", {"k=2"});
}
