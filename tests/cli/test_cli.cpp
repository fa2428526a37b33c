// End-to-end tests of the orthorl binary: train, sweep and report on tiny budgets, bad input,
// and a run killed with SIGKILL (and stopped with SIGTERM) that resumes bit-identically.
#include <doctest/doctest.h>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "../rl/run_compare.hpp"
#include "binary.hpp"
#include "tensor/atomic_file.hpp"
#include "tests/scratch.hpp"

extern char** environ;

namespace fs = std::filesystem;
using orthorl::read_file;
using orthorl::testing::metrics_without_wall;
using orthorl::testing::state_without_wall;
using orthorl::testing::wait_exit;
using orthorl::testing::wait_for;

namespace {

std::string tmpdir(const std::string& name) {
  return orthorl::testing::scratch_path("cli_" + name);
}

// Starts the binary with args, its output appended to log; returns the pid.
pid_t start(const std::vector<std::string>& args, const std::string& log) {
  return orthorl::testing::start_process(ORTHORL_BINARY, args, log);
}

int run(const std::vector<std::string>& args, const std::string& log = "/dev/null") {
  return wait_exit(start(args, log));
}

std::vector<std::string> train_args(const std::string& out, const std::string& steps) {
  return {"train", "--preset", "cartpole-dqn", "--k", "2", "--seed", "1", "--steps", steps,
          "--set", "learning_starts=1000", "--set", "buffer_size=3000", "--set", "batch_size=32",
          "--set", "epsilon_anneal_time=5000", "--set", "num_evals=20", "--set", "test_envs=8",
          "--set", "checkpoint_every_evals=1", "--out", out};
}

}  // namespace

TEST_CASE("a run killed with SIGKILL, then stopped with SIGTERM, resumes bit-identically") {
  const std::string full = tmpdir("full"), cut = tmpdir("cut");
  REQUIRE(run(train_args(full, "40000")) == 0);
  // Kill hard as soon as the first checkpoint exists.
  pid_t pid = start(train_args(cut, "40000"), "/dev/null");
  REQUIRE(wait_for([&] { return fs::exists(cut + "/checkpoint/state.ckpt"); }, 120));
  ::kill(pid, SIGKILL);
  CHECK(wait_exit(pid) == 128 + SIGKILL);
  REQUIRE(!fs::exists(cut + "/summary.json"));
  // Resume, and stop it again politely once it has moved on.
  auto resume = train_args(cut, "40000");
  resume.push_back("--resume");
  pid = start(resume, cut + "/log.txt");
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ::kill(pid, SIGTERM);
  const int code = wait_exit(pid);
  CHECK((code == 3 || code == 0));  // 0 if it finished before the signal arrived
  if (code == 3) REQUIRE(run(resume, cut + "/log.txt") == 0);
  CHECK(metrics_without_wall(full) == metrics_without_wall(cut));
  CHECK(state_without_wall(full) == state_without_wall(cut));
}

TEST_CASE("sweep, rerun and report write parseable files and refuse a different grid") {
  const std::string out = tmpdir("sweep");
  const std::vector<std::string> sweep = {
      "sweep", "--preset", "cartpole-dqn", "--k", "none,2", "--seeds", "2", "--steps", "3000",
      "--set", "learning_starts=500", "--set", "num_evals=3", "--set", "test_envs=4",
      "--jobs", "2", "--out", out};
  REQUIRE(run(sweep) == 0);
  for (const char* v : {"none", "fixed-k2"})
    for (int s = 0; s < 2; ++s) {
      const std::string dir = out + "/CartPole-v1/" + v + "/seed" + std::to_string(s);
      CHECK(nlohmann::json::parse(read_file(dir + "/summary.json"))["status"] == "finished");
      CHECK(nlohmann::json::parse(read_file(dir + "/config.json")).contains("build"));
      CHECK(read_file(dir + "/metrics.csv").find("env_steps,") == 0);
    }
  // A rerun skips everything; another grid in the same directory is refused with status 2.
  const std::string log = out + "/rerun.txt";
  REQUIRE(run(sweep, log) == 0);
  CHECK(read_file(log).find("4 already finished") != std::string::npos);
  auto other = sweep;
  other[4] = "none,4";
  CHECK(run(other) == 2);
  // A grown grid (one more k, one more seed) runs only what it adds.
  auto grown = sweep;
  grown[4] = "none,2,4";
  grown[6] = "3";
  REQUIRE(run(grown, log) == 0);
  CHECK(read_file(log).find("9 runs, 4 already finished, 5 finished now") != std::string::npos);
  CHECK(nlohmann::json::parse(read_file(out + "/sweep.json"))["seeds"] == 3);
  auto shrunk = grown;
  shrunk[6] = "2";
  CHECK(run(shrunk) == 2);
  // The report reads it all.
  REQUIRE(run({"report", out, "--no-plots", "--resamples", "1000"}) == 0);
  CHECK(nlohmann::json::parse(read_file(out + "/report.json")).is_object());
  CHECK(nlohmann::json::parse(read_file(out + "/scores_rliable.json")).is_object());
}

TEST_CASE("a sweep over two projection modes runs both, and the report tables both") {
  const std::string out = tmpdir("sweep_modes");
  REQUIRE(run({"sweep", "--preset", "cartpole-dqn", "--k", "none,2", "--seeds", "1",
               "--projection", "fixed,gaussian", "--steps", "2000", "--set",
               "learning_starts=500", "--set", "num_evals=2", "--set", "test_envs=4", "--jobs",
               "2", "--out", out}) == 0);
  for (const char* v : {"none", "fixed-k2", "gaussian-k2"})
    CHECK(fs::exists(out + "/CartPole-v1/" + v + "/seed0/summary.json"));
  CHECK(nlohmann::json::parse(read_file(out + "/sweep.json"))["projection"] ==
        nlohmann::json::array({"fixed", "gaussian"}));
  REQUIRE(run({"report", out, "--no-plots", "--resamples", "100"}) == 0);
  const nlohmann::json report = nlohmann::json::parse(read_file(out + "/report.json"));
  std::vector<std::string> modes;
  for (const auto& row : report["table"]) modes.push_back(row["projection"].get<std::string>());
  CHECK(modes == std::vector<std::string>{"none", "fixed", "gaussian"});
}

TEST_CASE("report pools several sweeps into one table, and refuses runs they share") {
  const std::string a = tmpdir("pool_a"), b = tmpdir("pool_b"), out = tmpdir("pool_out");
  const auto sweep = [](const std::string& ks, const std::string& dir) {
    return std::vector<std::string>{"sweep", "--preset", "cartpole-dqn", "--k", ks, "--seeds",
                                    "1", "--steps", "2000", "--set", "learning_starts=500",
                                    "--set", "num_evals=2", "--set", "test_envs=4", "--jobs",
                                    "2", "--out", dir};
  };
  REQUIRE(run(sweep("none", a)) == 0);
  REQUIRE(run(sweep("2", b)) == 0);
  const std::string log = out + ".log";
  CHECK(run({"report", a, b, "--no-plots", "--resamples", "100"}, log) == 2);
  CHECK(read_file(log).find("give --out DIR") != std::string::npos);
  REQUIRE(run({"report", a, b, "--out", out, "--no-plots", "--resamples", "100"}) == 0);
  const nlohmann::json report = nlohmann::json::parse(read_file(out + "/report.json"));
  std::vector<std::string> variants;
  for (const auto& row : report["table"]) variants.push_back(row["variant"].get<std::string>());
  CHECK(variants == std::vector<std::string>{"none", "fixed-k2"});
  CHECK(report["sweep"] == nlohmann::json::array({a, b}));
  CHECK(report["k_min"]["CartPole-v1"].contains("baseline"));
  // The same sweep twice: its runs would count twice, so it is refused.
  CHECK(run({"report", a, a, "--out", out, "--no-plots"}, log) == 2);
  CHECK(read_file(log).find("CartPole-v1/none/seed0 is in both") != std::string::npos);
  // --variants before the directories keeps one of them; a variant no sweep holds is refused.
  REQUIRE(run({"report", "--variants", "fixed-k2", a, b, "--out", out, "--no-plots",
               "--resamples", "100"}) == 0);
  const nlohmann::json only = nlohmann::json::parse(read_file(out + "/report.json"));
  REQUIRE(only["table"].size() == 1);
  CHECK(only["table"][0]["variant"] == "fixed-k2");
  CHECK(run({"report", a, b, "--out", out, "--variants", "none,gaussian-k2", "--no-plots"}, log) ==
        2);
  CHECK(read_file(log).find("no sweep directory holds variant 'gaussian-k2'; accepted: "
                            "fixed-k2, none") != std::string::npos);
}

TEST_CASE("bad input stops with one sentence and status 2") {
  const std::string out = tmpdir("bad");
  const std::string log = out + ".log";
  fs::remove(log);
  CHECK(run({"train", "--preset", "pong-dqn", "--out", out}, log) == 2);
  CHECK(run({"train", "--k", "200", "--out", out}, log) == 2);
  CHECK(run({"train", "--set", "learning_rate=1", "--out", out}, log) == 2);
  CHECK(run({"train", "--set", "lr=fast", "--out", out}, log) == 2);
  CHECK(run({"train", "--projection", "frozen", "--out", out}, log) == 2);
  CHECK(run({"train", "--set", "env=Pong-v5", "--out", out}, log) == 2);
  // An env DQN cannot act in is refused before the run directory is made.
  CHECK(run({"train", "--set", "env=Pendulum-v1", "--out", out + "/pendulum"}, log) == 2);
  CHECK(!fs::exists(out + "/pendulum"));
  // So is a config PPO cannot run: epsilon-random evaluation actions on MuJoCo's Box actions.
  CHECK(run({"train", "--preset", "halfcheetah-ppo", "--set", "test_epsilon=0.5", "--out",
             out + "/cheetah"},
            log) == 2);
  CHECK(!fs::exists(out + "/cheetah"));
  CHECK(run({"train", "--out", out, "--resume"}, log) == 2);
  CHECK(run({"train", "--steps", "0", "--out", out}, log) == 2);
  CHECK(run({"train", "--steps", "-5", "--out", out}, log) == 2);
  CHECK(run({"train", "--seed", "-1", "--out", out}, log) == 2);
  CHECK(run({"train", "--projection", "none", "--k", "5", "--out", out}, log) == 2);
  CHECK(run({"train", "--threads", "0", "--out", out}, log) == 2);
  CHECK(run({"train", "--resume", "--force", "--out", out}, log) == 2);
  CHECK(run({"train", "--config", out + "/missing.json", "--out", out}, log) == 2);
  CHECK(run({"report", out + "/nothing-here"}, log) == 2);
  CHECK(run({"frobnicate"}, log) == 2);
  const std::string text = read_file(log);
  CHECK(text.find("unknown preset 'pong-dqn'") != std::string::npos);
  CHECK(text.find("k = 200") != std::string::npos);
  CHECK(text.find("unknown config key 'learning_rate'") != std::string::npos);
  CHECK(text.find("--steps 0; accepted: an integer >= 1") != std::string::npos);
  CHECK(text.find("--steps -5; accepted") != std::string::npos);
  CHECK(text.find("--seed -1; accepted: an integer >= 0") != std::string::npos);
  CHECK(text.find("the baseline has no bottleneck") != std::string::npos);
  CHECK(text.find("env Pendulum-v1 has Box(1,) float32 actions; DQN needs a discrete action "
                  "space") != std::string::npos);
  CHECK(text.find("test_epsilon = 0.5 with the Box(6,) float32 actions of HalfCheetah-v4; "
                  "accepted: 0") != std::string::npos);
}

TEST_CASE("a run that fails for another reason exits 1 and loses nothing") {
  const std::string out = tmpdir("failed");
  const std::string log = out + ".log";
  fs::remove(log);
  // A corrupt checkpoint is refused, and the file is left as it was.
  fs::create_directories(out + "/checkpoint");
  orthorl::atomic_write_file(out + "/checkpoint/state.ckpt", "ORTHORL garbage");
  CHECK(run({"train", "--steps", "2000", "--out", out, "--resume"}, log) == 1);
  CHECK(read_file(out + "/checkpoint/state.ckpt") == "ORTHORL garbage");
  // A diverging loss.
  const std::string nan = tmpdir("diverged");
  CHECK(run({"train", "--steps", "3000", "--set", "learning_starts=500", "--set", "lr=1e30",
             "--out", nan},
            log) == 1);
  const std::string text = read_file(log);
  CHECK(text.find("not an orthorl checkpoint") != std::string::npos);
  CHECK(text.find("the run diverged") != std::string::npos);
}

TEST_CASE("a directory that holds a run is refused unless --resume or --force is given") {
  const std::string out = tmpdir("existing");
  const std::string log = out + ".log";
  auto args = train_args(out, "3000");
  REQUIRE(run(args) == 0);
  const std::string before = read_file(out + "/metrics.csv");
  const std::string before_without_wall = metrics_without_wall(out);
  CHECK(run(args, log) == 2);
  CHECK(read_file(log).find("already holds a run") != std::string::npos);
  CHECK(read_file(log).find("--resume") != std::string::npos);
  CHECK(read_file(out + "/metrics.csv") == before);
  args.push_back("--force");
  CHECK(run(args) == 0);
  CHECK(read_file(log).find("--force") != std::string::npos);
  CHECK(metrics_without_wall(out) == before_without_wall);
}

TEST_CASE("train --config RUN/config.json reruns the run with the same bytes") {
  const std::string first = tmpdir("config_first"), again = tmpdir("config_again");
  REQUIRE(run(train_args(first, "4000")) == 0);
  REQUIRE(run({"train", "--config", first + "/config.json", "--out", again}) == 0);
  CHECK(metrics_without_wall(first) == metrics_without_wall(again));
  CHECK(read_file(first + "/eval_episodes.csv") == read_file(again + "/eval_episodes.csv"));
  const auto a = nlohmann::json::parse(read_file(first + "/config.json"));
  const auto b = nlohmann::json::parse(read_file(again + "/config.json"));
  CHECK(a.at("config") == b.at("config"));
  CHECK(a.at("seed") == b.at("seed"));
}

TEST_CASE("the baseline config that crashed the effective rank trains to its end") {
  // Eigen 3.4's BDCSVD indexed out of range on the 61st evaluation's features of this run.
  const std::string out = tmpdir("rank_crash");
  CHECK(run({"train", "--preset", "cartpole-dqn", "--projection", "none", "--seed", "1",
             "--steps", "30000", "--out", out}) == 0);
  CHECK(fs::exists(out + "/summary.json"));
}

TEST_CASE("two sweeps on one directory never train one run twice") {
  const std::string out = tmpdir("two_sweeps");
  const std::vector<std::string> sweep = {
      "sweep", "--preset", "cartpole-dqn", "--k", "none,2", "--seeds", "1", "--steps", "6000",
      "--set", "learning_starts=500", "--set", "num_evals=3", "--set", "test_envs=4",
      "--jobs", "1", "--out", out};
  const pid_t a = start(sweep, out + ".a.log");
  const pid_t b = start(sweep, out + ".b.log");
  CHECK(wait_exit(a) == 0);
  CHECK(wait_exit(b) == 0);
  const std::string logs = read_file(out + ".a.log") + read_file(out + ".b.log");
  CHECK(logs.find("failed:") == std::string::npos);
  for (const char* v : {"none", "fixed-k2"}) {
    const std::string dir = out + "/CartPole-v1/" + v + "/seed0";
    CHECK(nlohmann::json::parse(read_file(dir + "/summary.json"))["status"] == "finished");
    // One process wrote it: its log holds one run's final line.
    const std::string run_log = read_file(dir + "/log.txt");
    CHECK(run_log.find("final eval return") == run_log.rfind("final eval return"));
  }
}

TEST_CASE("a sweep whose grid cannot run is refused before any run starts") {
  const std::string out = tmpdir("bad_grid");
  const std::string log = out + ".log";
  CHECK(run({"sweep", "--preset", "cartpole-dqn", "--k", "2", "--seeds", "1", "--projection",
             "fixed,orthogonal", "--out", out},
            log) == 2);
  CHECK(read_file(log).find("accepted: none, fixed, trainable, gaussian") != std::string::npos);
  CHECK(!fs::exists(out + "/CartPole-v1"));
}

TEST_CASE("a sweep over several --init trains each B once, and the report tables each") {
  const std::string out = tmpdir("sweep_init");
  REQUIRE(run({"sweep",
               "--preset",
               "cartpole-dqn",
               "--k",
               "none,2",
               "--seeds",
               "1",
               "--init",
               "qr,svd",
               "--steps",
               "2000",
               "--set",
               "learning_starts=500",
               "--set",
               "num_evals=2",
               "--set",
               "test_envs=4",
               "--jobs",
               "2",
               "--quiet",
               "--out",
               out}) == 0);
  const auto config = [&](const std::string& variant) {
    return nlohmann::json::parse(
        read_file(out + "/CartPole-v1/" + variant + "/seed0/config.json"))["config"];
  };
  CHECK(config("none")["projection_init"] == "qr");
  CHECK(config("fixed-k2")["projection_init"] == "qr");
  CHECK(config("fixed-k2+projection_init=svd")["projection_init"] == "svd");
  CHECK(nlohmann::json::parse(read_file(out + "/sweep.json"))["projection_init"] ==
        nlohmann::json::array({"qr", "svd"}));
  REQUIRE(run({"report", out, "--resamples", "100"}) == 0);
  const nlohmann::json report = nlohmann::json::parse(read_file(out + "/report.json"));
  // The SVD B is drawn in its baseline's panel: one panel (500 px, the PNG header's width).
  const std::string png = read_file(out + "/learning_curves.png");
  REQUIRE(png.size() > 24);
  const auto byte = [&](int i) { return uint32_t(uint8_t(png[size_t(i)])); };
  CHECK((byte(16) << 24 | byte(17) << 16 | byte(18) << 8 | byte(19)) == 500);
  std::vector<std::string> rows;
  for (const auto& row : report["table"])
    rows.push_back(row["variant"].get<std::string>() + "|" + row["setting"].get<std::string>());
  CHECK(rows == std::vector<std::string>{"none|", "fixed-k2|",
                                         "fixed-k2+projection_init=svd|projection_init=svd"});
  // An SVD B is held against the one baseline, which draws no B.
  const auto& k_min = report["k_min"];
  REQUIRE(k_min.contains("CartPole-v1+projection_init=svd"));
  CHECK(!k_min["CartPole-v1"]["baseline"].is_null());
  CHECK(k_min["CartPole-v1+projection_init=svd"]["baseline"] == k_min["CartPole-v1"]["baseline"]);
}

TEST_CASE("a sweep with --grid runs each setting, and the report gives each its own k_min") {
  const std::string out = tmpdir("sweep_grid");
  const std::vector<std::string> sweep = {
      "sweep", "--preset", "cartpole-dqn", "--k", "none,2", "--seeds", "1", "--grid",
      "lr=1e-4,5e-4", "--steps", "2000", "--set", "learning_starts=500", "--set", "num_evals=2",
      "--set", "test_envs=4", "--jobs", "2", "--quiet", "--out", out};
  REQUIRE(run(sweep) == 0);
  for (const char* v : {"none+lr=1e-4", "fixed-k2+lr=1e-4", "none+lr=5e-4", "fixed-k2+lr=5e-4"})
    CHECK(fs::exists(out + "/CartPole-v1/" + v + "/seed0/summary.json"));
  // Each run trained with its value, as its config.json records.
  const auto config = nlohmann::json::parse(
      read_file(out + "/CartPole-v1/fixed-k2+lr=5e-4/seed0/config.json"));
  CHECK(config.dump().find("\"lr\":0.0005") != std::string::npos);
  CHECK(nlohmann::json::parse(read_file(out + "/sweep.json"))["grid"][0]["key"] == "lr");
  // Another grid on the same directory is refused.
  auto other = sweep;
  other[8] = "lr=1e-3";
  CHECK(run(other) == 2);
  const std::string log = out + ".log";
  REQUIRE(run({"report", out, "--no-plots", "--resamples", "100"}, log) == 0);
  const nlohmann::json report = nlohmann::json::parse(read_file(out + "/report.json"));
  std::vector<std::string> settings;
  for (const auto& row : report["table"]) settings.push_back(row["setting"].get<std::string>());
  CHECK(settings == std::vector<std::string>{"lr=1e-4", "lr=1e-4", "lr=5e-4", "lr=5e-4"});
  CHECK(report["k_min"].contains("CartPole-v1+lr=1e-4"));
  CHECK(report["k_min"].contains("CartPole-v1+lr=5e-4"));
  CHECK(read_file(log).find("k_min CartPole-v1+lr=5e-4") != std::string::npos);
  // A key the sweep sets itself is refused before any run starts.
  const std::string bad = tmpdir("sweep_grid_bad");
  auto own = sweep;
  own[8] = "seed=1,2";
  own.back() = bad;
  CHECK(run(own, log) == 2);
  CHECK(read_file(log).find("--grid seed is not accepted") != std::string::npos);
  CHECK(!fs::exists(bad + "/CartPole-v1"));
}
