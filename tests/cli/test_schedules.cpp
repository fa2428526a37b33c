// The DQN schedules follow --steps through the real binary: epsilon anneals and learning starts
// at the paper's fractions of the budget, an explicit value in env steps still wins, and a run
// that can never learn is named (and refused under --strict).
#include <doctest/doctest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "binary.hpp"

using orthorl::read_file;
using orthorl::testing::run_binary;
using orthorl::testing::scratch_dir;

namespace {

// The value of `column` in the last row of a run's metrics.csv.
double last_value(const std::string& dir, const std::string& column) {
  std::stringstream in(read_file(dir + "/metrics.csv"));
  std::string header, line, last;
  std::getline(in, header);
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  std::stringstream h(header), row(last);
  for (std::string name, cell; std::getline(h, name, ',') && std::getline(row, cell, ',');)
    if (name == column) return std::stod(cell);
  FAIL("no column " << column << " in " << dir << "/metrics.csv");
  return 0;
}

std::vector<std::string> short_run(const std::string& out, const std::string& steps) {
  return {"train", "--k", "2", "--steps", steps, "--set", "num_evals=2", "--set",
          "test_envs=2", "--out", out};
}

nlohmann::json schedule_of(const std::string& dir) {
  return nlohmann::json::parse(read_file(dir + "/config.json")).at("schedule");
}

}  // namespace

TEST_CASE("--steps scales the epsilon anneal and learning starts, and config.json says so") {
  const std::string out = scratch_dir("scaled");
  const auto r = run_binary(short_run(out, "20000"));
  REQUIRE(r.status == 0);
  // Half of 20,000 steps anneals epsilon to its final value; learning starts at 2% of them.
  CHECK(last_value(out, "epsilon") == doctest::Approx(0.05));
  CHECK(schedule_of(out) == nlohmann::json{{"learning_starts", 400},
                                           {"epsilon_anneal_time", 10000}});
  CHECK(r.err.find("warning") == std::string::npos);
}

TEST_CASE("a schedule set in env steps overrides the fraction") {
  const std::string out = scratch_dir("absolute");
  auto args = short_run(out, "20000");
  args.insert(args.end(), {"--set", "epsilon_anneal_time=40000", "--set", "learning_starts=0"});
  REQUIRE(run_binary(args).status == 0);
  CHECK(last_value(out, "epsilon") == doctest::Approx(1.0 - 0.95 * 0.5));
  CHECK(schedule_of(out) == nlohmann::json{{"learning_starts", 0},
                                           {"epsilon_anneal_time", 40000}});
  const auto config = nlohmann::json::parse(read_file(out + "/config.json")).at("config");
  CHECK(config.at("epsilon_anneal_time") == 40000);
  CHECK(config.at("epsilon_anneal_fraction") == 0.5);
}

TEST_CASE("a run that can never learn is warned about, and refused under --strict") {
  const std::string out = scratch_dir("never");
  // 500 steps: the default replay buffer (10,000) is larger than the run.
  auto r = run_binary(short_run(out, "500"));
  CHECK(r.status == 0);
  CHECK(r.err.find("warning: the replay buffer (buffer_size = 10000) is larger than the run") !=
        std::string::npos);
  // Learning set to start at the last step: it never learns.
  auto args = short_run(out, "500");
  args.insert(args.end(), {"--set", "learning_starts=500", "--set", "buffer_size=200",
                           "--strict", "--force"});
  r = run_binary(args);
  CHECK(r.status == 2);
  CHECK(r.err.find("--strict: the run never learns: learning_starts = 500 is at or after its "
                   "last step") != std::string::npos);
  CHECK(std::filesystem::exists(out + "/summary.json"));  // refused before --force discarded it
  // Under --strict, a run that can learn trains as before.
  args = short_run(out, "2000");
  args.insert(args.end(), {"--set", "buffer_size=1000", "--strict", "--force"});
  CHECK(run_binary(args).status == 0);
}

TEST_CASE("a sweep warns once per cell that can never learn, and --strict refuses the grid") {
  const std::string out = scratch_dir("sweep_never");
  std::vector<std::string> sweep = {"sweep", "--k", "none,2", "--seeds", "2", "--steps", "500",
                                    "--set", "num_evals=1", "--set", "test_envs=2", "--quiet",
                                    "--out", out};
  auto strict = sweep;
  strict.push_back("--strict");
  auto r = run_binary(strict);
  CHECK(r.status == 2);
  CHECK(r.err.find("sweep --strict: the cell CartPole-v1/none: the replay buffer (buffer_size = "
                   "10000) is larger than the run") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(out + "/sweep.json"));  // refused before it started
  r = run_binary(sweep);
  CHECK(r.status == 0);
  // One warning per cell (2), not per run (4).
  size_t warnings = 0;
  for (size_t at = r.err.find("warning:"); at != std::string::npos;
       at = r.err.find("warning:", at + 1))
    ++warnings;
  CHECK(warnings == 2);
}
