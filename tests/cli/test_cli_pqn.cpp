// PQN through the real binary: train, eval, sweep and report find it by its preset alone.
#include <doctest/doctest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "binary.hpp"

namespace fs = std::filesystem;
using orthorl::testing::lines;
using orthorl::testing::run_binary;

namespace {

// minatar-pqn shrunk to 4 iterations of 8 envs x 8 steps and 2 evaluations of 4 episodes.
std::vector<std::string> tiny(std::vector<std::string> args) {
  for (const char* kv : {"num_envs=8", "num_steps=8", "num_minibatches=4", "num_evals=2",
                         "test_envs=4", "encoder_width=16"}) {
    args.push_back("--set");
    args.push_back(kv);
  }
  return args;
}

}  // namespace

TEST_CASE("train --preset minatar-pqn runs PQN, and eval repeats its last evaluation") {
  const std::string run = orthorl::testing::scratch_path("cli_pqn_run");
  fs::remove_all(run);
  const auto o = run_binary(tiny({"train", "--preset", "minatar-pqn", "--k", "2", "--seed", "1",
                                  "--steps", "256", "--quiet", "--out", run}));
  REQUIRE_MESSAGE(o.status == 0, o.err);
  const nlohmann::json config = nlohmann::json::parse(orthorl::read_file(run + "/config.json"));
  CHECK(config["algorithm"] == "pqn");
  CHECK(config["schedule"]["iterations"] == 4);
  CHECK(config["schedule"]["gradient_steps"] == 4 * 2 * 4);
  const auto rows = lines(orthorl::read_file(run + "/metrics.csv"));
  REQUIRE(rows.size() == 3);
  CHECK(rows.front().find(",td_loss,q_mean,epsilon,lr,") != std::string::npos);
  const auto e = run_binary({"eval", run});
  REQUIRE_MESSAGE(e.status == 0, e.err);
  const nlohmann::json j = nlohmann::json::parse(e.out);
  CHECK(j["algorithm"] == "pqn");
  CHECK(j["env"] == "Breakout-MinAtar");
  CHECK(j["episodes"] == 4);
  const nlohmann::json summary = nlohmann::json::parse(orthorl::read_file(run + "/summary.json"));
  CHECK(j["return_mean"] == summary["final_eval_return"]);
}

TEST_CASE("sweep and report take the PQN presets as they take DQN's") {
  const std::string dir = orthorl::testing::scratch_path("cli_pqn_sweep");
  fs::remove_all(dir);
  const auto s = run_binary(tiny({"sweep", "--preset", "breakout-pqn", "--k", "none,2", "--seeds",
                                  "1", "--steps", "128", "--quiet", "--out", dir}));
  REQUIRE_MESSAGE(s.status == 0, s.err);
  const auto r =
      run_binary({"report", dir, "--no-plots", "--resamples", "100", "--curve-resamples", "100"});
  REQUIRE_MESSAGE(r.status == 0, r.err);
  const std::string md = orthorl::read_file(dir + "/report.md");
  CHECK(md.find("Breakout-MinAtar") != std::string::npos);
  CHECK(md.find("| Breakout-MinAtar | none |") != std::string::npos);
  CHECK(md.find("| Breakout-MinAtar | fixed | 2 | 1 |") != std::string::npos);
  CHECK(md.find("2 runs finished") != std::string::npos);
}

TEST_CASE("a PQN config value out of range is refused with status 2, naming it") {
  const auto o = run_binary({"train", "--preset", "minatar-pqn", "--set", "epsilon_decay=2",
                             "--out", orthorl::testing::scratch_path("cli_pqn_bad")});
  CHECK(o.status == 2);
  CHECK(o.err.find("epsilon_decay must be in [0, 1]") != std::string::npos);
}
