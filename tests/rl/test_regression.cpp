// What training computes must not change: three full-budget DQN runs against the files their
// configs wrote before (tests/data/regression/README.md), every column but the wall-clock ones.
// Optimised builds train the whole 500k steps; sanitizer and debug builds, which run many times
// slower, the first 50k, whose rows are the same computation. float32 products round
// differently with other SIMD widths and GEMM kernels, so the data is kept per (instruction set,
// GEMM backend) of the build, and tools/record_regression.sh records it for a new one; a build
// without data of its own says so and compares nothing.
#include <doctest/doctest.h>

#include <filesystem>
#include <sstream>

#include "rl/experiments/presets.hpp"
#include "run_compare.hpp"
#include "tensor/atomic_file.hpp"
#include "tensor/gemm.hpp"

using namespace orthorl;
using namespace orthorl::rl;

namespace {

#ifdef NDEBUG
constexpr int64_t kSteps = 500000;
#else
constexpr int64_t kSteps = 50000;
#endif

// The build's key: its widest SIMD and its GEMM backend (tools/record_regression.sh).
std::string build_key() {
#if defined(__AVX512F__)
  const std::string simd = "avx512";
#elif defined(__AVX2__)
  const std::string simd = "avx2";
#else
  const std::string simd = "sse";
#endif
  return simd + (std::string(gemm_backend()) == "Eigen" ? "-eigen" : "-orthorl");
}

// The first lines of a file that fall at or before env step kSteps (column 0 is env_steps).
std::string lines_up_to(const std::string& text) {
  std::stringstream in(text);
  std::string out, line;
  std::getline(in, line);
  out = line + "\n";
  while (std::getline(in, line))
    if (std::stoll(line.substr(0, line.find(','))) <= kSteps) out += line + "\n";
  return out;
}

void check_unchanged(const std::string& name, const std::string& preset,
                     const std::vector<std::string>& overrides) {
  const std::string data = std::string(ORTHORL_TEST_DATA) + "/regression/" + build_key() + "/" + name;
  if (!std::filesystem::exists(data)) {
    MESSAGE("no regression data for a build of " << build_key()
            << ": not compared (record it with tools/record_regression.sh)");
    return;
  }
  const std::string dir =
      (std::filesystem::temp_directory_path() / ("orthorl_regression_" + name)).string();
  std::filesystem::remove_all(dir);
  const ResolvedConfig c = resolve_config({preset, "", overrides});
  TrainOptions opt{dir};
  if (kSteps < c.config.at("total_timesteps").get<int64_t>()) opt.stop_at_steps = kSteps + 1;
  find_agent(c.agent).train(c.config, 0, opt);
  const std::string want_dir = dir + "_want";
  std::filesystem::create_directories(want_dir);
  atomic_write_file(want_dir + "/metrics.csv", lines_up_to(read_file(data + "/metrics.csv")));
  CHECK(testing::metrics_without_wall(dir) == testing::metrics_without_wall(want_dir));
  CHECK(read_file(dir + "/eval_episodes.csv") ==
        lines_up_to(read_file(data + "/eval_episodes.csv")));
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
