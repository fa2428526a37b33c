// `orthorl eval RUN` on a real run directory: the JSON it writes, that its default repeats the
// run's last evaluation, and bad input.
#include <doctest/doctest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "binary.hpp"

namespace fs = std::filesystem;
using orthorl::testing::lines;
using orthorl::testing::run_binary;

namespace {

// A short finished CartPole run with 8 evaluation episodes, trained once for every test here.
const std::string& trained_run() {
  static const std::string dir = [] {
    const std::string d = orthorl::testing::scratch_path("cli_eval_run");
    fs::remove_all(d);
    const auto o = run_binary({"train",
                               "--preset",
                               "cartpole-dqn",
                               "--k",
                               "2",
                               "--seed",
                               "3",
                               "--steps",
                               "3000",
                               "--set",
                               "learning_starts=500",
                               "--set",
                               "buffer_size=2000",
                               "--set",
                               "batch_size=32",
                               "--set",
                               "num_evals=3",
                               "--set",
                               "test_envs=8",
                               "--out",
                               d});
    REQUIRE_MESSAGE(o.status == 0, o.err);
    return d;
  }();
  return dir;
}

// A column of the last row of a run's metrics.csv, as written.
std::string last_metric(const std::string& run, const std::string& name) {
  const auto rows = lines(orthorl::read_file(run + "/metrics.csv"));
  auto cells = [](const std::string& row) {
    std::vector<std::string> out;
    size_t start = 0;
    for (size_t comma; (comma = row.find(',', start)) != std::string::npos; start = comma + 1)
      out.push_back(row.substr(start, comma - start));
    out.push_back(row.substr(start));
    return out;
  };
  const auto header = cells(rows.front()), last = cells(rows.back());
  for (size_t c = 0; c < header.size(); ++c)
    if (header[c] == name) return last[c];
  FAIL("no column " << name);
  return "";
}

}  // namespace

TEST_CASE("eval RUN repeats the run's last evaluation with the same evaluator, as JSON") {
  const std::string& run = trained_run();
  const auto o = run_binary({"eval", run});
  REQUIRE_MESSAGE(o.status == 0, o.err);
  const nlohmann::json j = nlohmann::json::parse(o.out);
  CHECK(j["env"] == "CartPole-v1");
  CHECK(j["algorithm"] == "dqn");
  CHECK(j["variant"] == "fixed-k2");
  CHECK(j["seed"] == 3);
  CHECK(j["env_steps"] == 3000);
  CHECK(j["episodes"] == 8);
  CHECK(j["returns"].size() == 8);
  CHECK(j["lengths"].size() == 8);
  CHECK(j["eval_seed"] == 1'000'000'007ull + 2);
  // The last metrics row's figures, to the last bit.
  CHECK(j["return_mean"].get<double>() == std::stod(last_metric(run, "eval_return_mean")));
  CHECK(j["return_std"].get<double>() == std::stod(last_metric(run, "eval_return_std")));
  CHECK(j["effective_rank"].get<double>() == std::stod(last_metric(run, "effective_rank")));
  CHECK(j["h_norm"].get<double>() == std::stod(last_metric(run, "h_norm")));
}

TEST_CASE("eval RUN --episodes N --seed S --out FILE writes N episodes from that seed") {
  const std::string& run = trained_run();
  const std::string file = orthorl::testing::scratch_path("cli_eval.json");
  fs::remove(file);
  const auto o = run_binary({"eval", run, "--episodes", "3", "--seed", "11", "--out", file});
  REQUIRE_MESSAGE(o.status == 0, o.err);
  CHECK(o.out.empty());
  const nlohmann::json j = nlohmann::json::parse(orthorl::read_file(file));
  CHECK(j["episodes"] == 3);
  CHECK(j["eval_seed"] == 11);
  CHECK(j["returns"].size() == 3);
  // The same request gives the same bytes.
  const auto again = run_binary({"eval", run, "--episodes", "3", "--seed", "11"});
  CHECK(nlohmann::json::parse(again.out) == j);
}

TEST_CASE("eval refuses what is not a run directory, and bad counts, with status 2") {
  const std::string missing = orthorl::testing::scratch_path("cli_no_such_run");
  fs::remove_all(missing);
  const auto o = run_binary({"eval", missing});
  CHECK(o.status == 2);
  CHECK(o.err.find(missing + " is not a run directory") != std::string::npos);
  // A directory with a config.json that is not a run's.
  fs::create_directories(missing);
  orthorl::atomic_write_file(missing + "/config.json", "{\"lr\": 0.001}");
  const auto not_run = run_binary({"eval", missing});
  CHECK(not_run.status == 2);
  CHECK(not_run.err.find("is not a run's config.json") != std::string::npos);
  const auto bad = run_binary({"eval", trained_run(), "--episodes", "0"});
  CHECK(bad.status == 2);
  CHECK(bad.err.find("--episodes 0; accepted: an integer in [1, 100000]") != std::string::npos);
  const auto no_args = run_binary({"eval"});
  CHECK(no_args.status == 2);
}

TEST_CASE("env play --run prints the trained policy's CartPole episode, one line per step") {
  const auto o = run_binary({"env", "play", "--run", trained_run(), "--seed", "4"});
  REQUIRE_MESSAGE(o.status == 0, o.err);
  const auto rows = lines(o.out);
  REQUIRE(rows.size() >= 2);
  // t=1 ... t=T, each with the action taken and the running return, then the summary.
  const int steps = int(rows.size()) - 1;
  for (int t = 1; t <= steps; ++t) {
    const std::string& row = rows[size_t(t - 1)];
    CHECK(row.rfind("t=" + std::to_string(t) + " action=", 0) == 0);
    CHECK((row.find(" action=0 ") != std::string::npos ||
           row.find(" action=1 ") != std::string::npos));
    CHECK(row.find(" return=" + std::to_string(t) + " ") != std::string::npos);
  }
  CHECK(rows.back().rfind("episode over (", 0) == 0);
  CHECK(rows.back().find("after " + std::to_string(steps) + " steps, return " +
                         std::to_string(steps)) != std::string::npos);
  // The same seed plays the same episode.
  CHECK(run_binary({"env", "play", "--run", trained_run(), "--seed", "4"}).out == o.out);
}

TEST_CASE("env play refuses a bad --run, and --run with --env, with status 2") {
  const auto o = run_binary({"env", "play", "--run", "/nonexistent/run"});
  CHECK(o.status == 2);
  CHECK(o.err.find("/nonexistent/run is not a run directory") != std::string::npos);
  const auto both = run_binary({"env", "play", "--run", trained_run(), "--env", "CartPole-v1"});
  CHECK(both.status == 2);
  CHECK(both.err.find("drop --env") != std::string::npos);
  const auto neither = run_binary({"env", "play"});
  CHECK(neither.status == 2);
  CHECK(neither.err.find("--run RUN") != std::string::npos);
}

TEST_CASE("env play --run draws a MinAtar frame per step of the trained policy") {
  const std::string d = orthorl::testing::scratch_path("cli_play_breakout");
  fs::remove_all(d);
  const auto trained = run_binary({"train",
                                   "--preset",
                                   "cartpole-dqn",
                                   "--set",
                                   "env=Breakout-MinAtar",
                                   "--k",
                                   "2",
                                   "--steps",
                                   "1000",
                                   "--set",
                                   "learning_starts=500",
                                   "--set",
                                   "buffer_size=1000",
                                   "--set",
                                   "batch_size=16",
                                   "--set",
                                   "num_evals=1",
                                   "--set",
                                   "test_envs=2",
                                   "--out",
                                   d});
  REQUIRE_MESSAGE(trained.status == 0, trained.err);
  const auto o = run_binary({"env", "play", "--run", d});
  REQUIRE_MESSAGE(o.status == 0, o.err);
  // Not a terminal: the frames one after another, each under its header line, then the summary.
  const auto rows = lines(o.out);
  REQUIRE(!rows.empty());
  CHECK(rows.back().rfind("episode over (", 0) == 0);
  int frames = 0;
  for (const std::string& row : rows)
    if (row.rfind("Breakout-MinAtar played by " + d + "  t=", 0) == 0) ++frames;
  CHECK(frames >= 1);
  CHECK(rows.back().find("after " + std::to_string(frames) + " steps") != std::string::npos);
  CHECK(o.out.find("\x1b[2J") == std::string::npos);
}

TEST_CASE("manifold --run writes h, the value and the action of every evaluation step") {
  const std::string& run = trained_run();
  const std::string out = orthorl::testing::scratch_path("cli_manifold");
  fs::remove_all(out);
  const auto o =
      run_binary({"manifold", "--run", run, "--episodes", "3", "--out", out, "--no-plots"});
  REQUIRE_MESSAGE(o.status == 0, o.err);
  const nlohmann::json m = nlohmann::json::parse(orthorl::read_file(out + "/manifold.json"));
  CHECK(m["k"] == 2);
  CHECK(m["episodes"] == 3);
  CHECK(m["variant"] == "fixed-k2");
  CHECK(m["eval_seed"] == 1'000'000'007ull + 2);  // the run's last evaluation's episodes
  const std::string csv = orthorl::read_file(out + "/manifold.csv");
  const auto rows = lines(csv);
  REQUIRE(!rows.empty());
  CHECK(rows.front() == "episode,t,action,value,h0,h1");
  // One row per step of each episode, by episode then t.
  size_t steps = 0;
  for (const auto& l : m["lengths"]) steps += l.get<size_t>();
  CHECK(rows.size() == steps + 1);
  CHECK(rows[1].rfind("0,0,", 0) == 0);
  CHECK(rows.back().rfind("2," + std::to_string(m["lengths"][2].get<int>() - 1) + ",", 0) == 0);
  // The returns are the evaluator's: those of `eval` on the same episodes.
  const auto e = run_binary({"eval", run, "--episodes", "3"});
  REQUIRE(e.status == 0);
  CHECK(nlohmann::json::parse(e.out)["returns"] == m["returns"]);
  // The same request gives the same bytes.
  const std::string again = out + "_again";
  REQUIRE(run_binary({"manifold", "--run", run, "--episodes", "3", "--out", again, "--no-plots"})
              .status == 0);
  CHECK(orthorl::read_file(again + "/manifold.csv") == csv);
}

TEST_CASE("manifold refuses a missing run and bad counts with status 2") {
  const std::string missing = orthorl::testing::scratch_path("cli_manifold_missing");
  fs::remove_all(missing);
  const auto o = run_binary({"manifold", "--run", missing});
  CHECK(o.status == 2);
  CHECK(o.err.find("is not a run directory") != std::string::npos);
  const auto bad = run_binary({"manifold", "--run", trained_run(), "--episodes", "0"});
  CHECK(bad.status == 2);
  CHECK(bad.err.find("--episodes 0; accepted: an integer in [1, 10000]") != std::string::npos);
  CHECK(run_binary({"manifold"}).status == 2);
}
