// The plot scripts of tools/ as a user runs them: --help, and where they write by default.
#include <doctest/doctest.h>

#include <filesystem>

#include "binary.hpp"

namespace fs = std::filesystem;
using orthorl::testing::run_binary;
using orthorl::testing::run_program;

namespace {
const std::string kTools = fs::canonical(std::string(ORTHORL_TEST_DATA) + "/../../tools").string();
}  // namespace

TEST_CASE("plot_report.py --help prints its usage instead of reading a directory named --help") {
  const auto o = run_program("python3", {kTools + "/plot_report.py", "--help"});
  CHECK_MESSAGE(o.status == 0, o.err);
  CHECK(o.out.find("usage: plot_report.py") != std::string::npos);
  CHECK(o.out.find("SWEEP_DIR") != std::string::npos);
  // A directory without a report says what to run.
  const auto missing = run_program("python3", {kTools + "/plot_report.py", "/nonexistent"});
  CHECK(missing.status == 2);
  CHECK(missing.err.find("run `orthorl report /nonexistent` first") != std::string::npos);
}

TEST_CASE("plot_theory.py --help works, and by default it writes under runs/, not docs/") {
  const auto help = run_program("python3", {kTools + "/plot_theory.py", "--help"});
  CHECK_MESSAGE(help.status == 0, help.err);
  CHECK(help.out.find("usage: plot_theory.py") != std::string::npos);
  // The theory checks' JSON, plotted from a scratch directory with the default --out.
  const fs::path dir = orthorl::testing::scratch_path("tools_theory");
  fs::create_directories(dir);
  const auto theory = run_binary({"theory", "--json"});
  REQUIRE(theory.status == 0);
  orthorl::atomic_write_file((dir / "theory.json").string(), theory.out);
  const auto o = run_program("python3", {kTools + "/plot_theory.py", "theory.json"}, dir.string());
  CHECK_MESSAGE(o.status == 0, o.err);
  CHECK(fs::exists(dir / "runs/theory/rank_threshold.png"));
  CHECK(fs::exists(dir / "runs/theory/gaussian_basis.png"));
  CHECK_FALSE(fs::exists(dir / "docs"));
}

TEST_CASE("plot_manifold.py draws h by value, action and time at k = 2, and says why not at k = 4") {
  const auto help = run_program("python3", {kTools + "/plot_manifold.py", "--help"});
  CHECK_MESSAGE(help.status == 0, help.err);
  CHECK(help.out.find("usage: plot_manifold.py") != std::string::npos);
  const fs::path dir = orthorl::testing::scratch_path("tools_manifold");
  fs::create_directories(dir);
  const auto missing = run_program("python3", {kTools + "/plot_manifold.py", dir.string()});
  CHECK(missing.status == 2);
  CHECK(missing.err.find("run `orthorl manifold --run RUN") != std::string::npos);
  // Two short episodes of a k = 2 manifold, as `orthorl manifold` writes them.
  const std::string meta = R"({"env": "CartPole-v1", "algorithm": "dqn", "variant": "fixed-k2",
    "env_steps": 1000, "k": K})";
  auto write = [&](int k, const std::string& rows) {
    std::string m = meta;
    m.replace(m.find('K'), 1, std::to_string(k));
    orthorl::atomic_write_file((dir / "manifold.json").string(), m);
    std::string header = "episode,t,action,value";
    for (int j = 0; j < k; ++j) header += ",h" + std::to_string(j);
    orthorl::atomic_write_file((dir / "manifold.csv").string(), header + "\n" + rows);
  };
  write(2, "0,0,1,1.5,0.1,0.2\n0,1,0,1.2,0.3,0.1\n0,2,1,0.9,0.2,-0.4\n1,0,0,1.4,-0.1,0.5\n");
  const auto two = run_program("python3", {kTools + "/plot_manifold.py", dir.string()});
  CHECK_MESSAGE(two.status == 0, two.err);
  CHECK(fs::exists(dir / "manifold.png"));
  write(4, "0,0,1,1.5,0.1,0.2,0.3,0.4\n");
  const auto four = run_program("python3", {kTools + "/plot_manifold.py", dir.string()});
  CHECK(four.status == 2);
  CHECK(four.err.find("k = 4") != std::string::npos);
}
