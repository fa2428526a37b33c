#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "rl/agents/dqn.hpp"
#include "tensor/archive.hpp"
#include "run_compare.hpp"
#include "tensor/atomic_file.hpp"
#include "tests/envs/archive_edit.hpp"
#include "tests/scratch.hpp"

using namespace orthorl;
using namespace orthorl::rl;
using orthorl::testing::check_resume_identical;
using orthorl::testing::check_same_run;

namespace {

// Three steps per episode; obs = (t); reward 1 per step; ends at t = 3 by termination or by a
// time limit (truncation), as constructed.
class ThreeStepEnv : public envs::Env {
 public:
  explicit ThreeStepEnv(bool truncate) : truncate_(truncate) {
    obs_ = envs::Space::box({1}, {0}, {3});
    act_ = envs::Space::discrete(2);
  }
  std::string id() const override { return "ThreeStep"; }
  const envs::Space& observation_space() const override { return obs_; }
  const envs::Space& action_space() const override { return act_; }
  void reset(std::optional<uint64_t>, std::span<float> o) override {
    t_ = 0;
    o[0] = 0;
  }
  envs::StepResult step(envs::ActionView, std::span<float> o) override {
    ++t_;
    o[0] = float(t_);
    envs::StepResult r;
    r.reward = 1;
    (truncate_ ? r.truncated : r.terminated) = t_ == 3;
    return r;
  }
  std::string render() const override { return "t=" + std::to_string(t_); }

 private:
  bool truncate_;
  int t_ = 0;
  envs::Space obs_, act_;
};

// The TD targets of the three stored transitions with Q_target(s', .) = (s', 2 s').
std::vector<float> targets_of_three_steps(bool truncate, double gamma) {
  envs::VectorEnv venv(1, [truncate] { return std::make_unique<ThreeStepEnv>(truncate); }, 1);
  venv.reset(0);
  ReplayBuffer buf(8, 1);
  const std::vector<int> actions = {0};
  for (int t = 0; t < 3; ++t) {
    const std::vector<float> before(venv.obs().begin(), venv.obs().end());
    venv.step(actions);
    store_step(buf, before, actions, venv);
  }
  // Sample until each of the three slots has been seen (sampling is uniform with replacement).
  Rng rng(1);
  ReplayBuffer::Batch b;
  buf.sample(64, rng, b);
  std::vector<float> y_of_s(3, -1);
  Tensor q_next(Shape{64, 2});
  for (int i = 0; i < 64; ++i) {
    q_next[2 * i] = b.next_obs[i];
    q_next[2 * i + 1] = 2 * b.next_obs[i];
  }
  Tensor y;
  td_targets(b.reward, b.not_terminated, q_next, gamma, y);
  for (int i = 0; i < 64; ++i) y_of_s[int(b.obs[i])] = y[i];
  return y_of_s;
}

std::string tmpdir(const std::string& name) {
  return orthorl::testing::scratch_path("dqn_" + name);
}

DqnExperiment tiny_config() {
  DqnExperiment c;  // the cartpole-dqn preset

  c.run.total_timesteps = 6000;
  c.algo.learning_starts = 1000;
  c.algo.buffer_size = 2000;
  c.algo.batch_size = 32;
  c.algo.epsilon_anneal_time = 3000;
  c.run.num_evals = 6;
  c.run.test_envs = 8;
  c.run.checkpoint_every_evals = 1;
  return c;
}

}  // namespace

TEST_CASE("truncation bootstraps from the final observation, termination does not (3 steps)") {
  const double gamma = 0.5;
  // Q_target(s', .) = (s', 2 s') so max = 2 s'. Transitions: s=0 -> s'=1, 1 -> 2, 2 -> 3 (end).
  const auto trunc = targets_of_three_steps(true, gamma);
  CHECK(trunc[0] == doctest::Approx(1 + 0.5 * 2));
  CHECK(trunc[1] == doctest::Approx(1 + 0.5 * 4));
  CHECK(trunc[2] == doctest::Approx(1 + 0.5 * 6));  // truncated: bootstrap from s' = 3
  const auto term = targets_of_three_steps(false, gamma);
  CHECK(term[0] == doctest::Approx(2.0));
  CHECK(term[1] == doctest::Approx(3.0));
  CHECK(term[2] == doctest::Approx(1.0));  // terminated: no bootstrap
}

TEST_CASE("DQN on CartPole with a small budget learns far above the random policy") {
  DqnExperiment c;  // the cartpole-dqn preset

  c.run.total_timesteps = 40000;
  c.algo.learning_starts = 2000;
  c.algo.epsilon_anneal_time = 15000;
  c.algo.target_update_interval = 200;
  c.algo.lr = 1e-3;
  c.run.num_evals = 4;
  c.run.test_envs = 32;
  c.network.k = 4;
  const TrainResult r = train_dqn(c, 0, {});
  CHECK(r.status == "finished");
  CHECK(r.env_steps == 40000);
  CHECK(r.metrics.size() == 4);
  // A uniform-random policy averages about 22 steps on CartPole.
  CHECK(r.final_eval_return > 100);
}

TEST_CASE("a run gives identical bytes at 1 and 2 threads") {
  DqnExperiment c = tiny_config();
  const std::string a = tmpdir("t1"), b = tmpdir("t2");
  c.run.threads = 1;
  train_dqn(c, 3, {a});
  c.run.threads = 2;
  train_dqn(c, 3, {b});
  check_same_run(a, b);
  // The config differs only in its thread count.
  CHECK(read_file(a + "/summary.json").find("\"finished\"") != std::string::npos);
}

TEST_CASE("a stopped and resumed run ends bit-identical to an uninterrupted one") {
  DqnExperiment c = tiny_config();
  const std::string full = tmpdir("full"), cut = tmpdir("cut");
  // Stopped mid-interval: the accumulators and the buffer are saved half-way.
  const TrainResult first = check_resume_identical(
      [&](const TrainOptions& o) { return train_dqn(c, 5, o); }, full, cut, 2500);
  CHECK(first.env_steps < c.run.total_timesteps);
}

TEST_CASE("resume refuses a missing checkpoint and a checkpoint of another config") {
  DqnExperiment c = tiny_config();
  const std::string dir = tmpdir("other");
  TrainOptions resume{dir};
  resume.resume = true;
  CHECK_THROWS_WITH_AS(train_dqn(c, 0, resume), doctest::Contains("no checkpoint"), InputError);
  TrainOptions stop{dir};
  stop.stop_at_steps = 1500;
  train_dqn(c, 0, stop);
  c.algo.lr = 1e-3;
  CHECK_THROWS_WITH_AS(train_dqn(c, 0, resume), doctest::Contains("different config"),
                       InputError);
}

TEST_CASE("resume takes a checkpoint of an older build, whose config lacks the keys added since") {
  DqnExperiment c = tiny_config();
  const std::string dir = tmpdir("older"), full = tmpdir("older-full");
  TrainOptions stop{dir};
  stop.stop_at_steps = 1500;
  train_dqn(c, 0, stop);
  // The checkpoint as a build without the key encoder_layer_norm (at its default here) wrote it.
  const std::string path = dir + "/checkpoint/state.ckpt";
  const std::string today = read_file(path);
  std::string config;
  Archive::load(path)("config", config);
  nlohmann::json saved = nlohmann::json::parse(config);
  REQUIRE(saved.at("encoder_layer_norm") == false);
  saved.erase("encoder_layer_norm");
  const auto write_config = [&](const nlohmann::json& config) {
    atomic_write_file(path, test::with_bytes_field(today, "config", config.dump()));
  };
  TrainOptions resume{dir};
  resume.resume = true;
  SUBCASE("the key at its default: resumed, to the bytes of an uninterrupted run") {
    write_config(saved);
    train_dqn(c, 0, resume);
    train_dqn(c, 0, {full});
    CHECK(read_file(dir + "/eval_episodes.csv") == read_file(full + "/eval_episodes.csv"));
  }
  SUBCASE("the key away from its default: refused, naming it") {
    write_config(saved);
    c.network.encoder_layer_norm = true;
    CHECK_THROWS_WITH_AS(train_dqn(c, 0, resume),
                         doctest::Contains("encoder_layer_norm: checkpoint (not recorded; default "
                                           "false), this run true"),
                         InputError);
  }
  SUBCASE("a key this build does not know: refused, naming it") {
    saved["encoder_layer_norm"] = false;
    saved["retired_key"] = 3;
    write_config(saved);
    CHECK_THROWS_WITH_AS(train_dqn(c, 0, resume),
                         doctest::Contains("retired_key: checkpoint 3, unknown to this build"),
                         InputError);
  }
}

TEST_CASE("a diverging loss stops the run naming the step and keeps the last good checkpoint") {
  DqnExperiment c = tiny_config();
  c.algo.lr = 1e30;
  const std::string dir = tmpdir("nan");
  CHECK_THROWS_WITH_AS(train_dqn(c, 0, {dir}), doctest::Contains("at env step"), RunError);
  // Whatever checkpoint exists was written before the divergence and holds finite weights.
  if (std::filesystem::exists(dir + "/checkpoint/state.ckpt")) {
    for (const auto& [name, bytes] : Archive::load(dir + "/checkpoint/state.ckpt").entries()) {
      if (name.rfind("agent/online/", 0) != 0) continue;
      const size_t header = 1 + 4 * size_t(uint8_t(bytes[0]));  // rank, dims
      for (size_t i = header; i + 4 <= bytes.size(); i += 4) {
        float w;
        std::memcpy(&w, bytes.data() + i, 4);
        CHECK(std::isfinite(w));
      }
    }
  }
}
