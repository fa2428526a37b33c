// `orthorl env` as a user runs it: help, trace and check.
#include <doctest/doctest.h>

#include <nlohmann/json.hpp>

#include "binary.hpp"

using orthorl::testing::lines;
using orthorl::testing::run_binary;

TEST_CASE("env --help names the subcommands that exist") {
  const auto o = run_binary({"env", "--help"});
  CHECK(o.status == 0);
  for (const char* sub : {"list", "trace", "stats", "play", "check"})
    CHECK_MESSAGE(o.out.find(sub) != std::string::npos, sub);
  CHECK(o.out.find("measure") == std::string::npos);
}

TEST_CASE("env trace starts with the reset observation at t = 0, then one row per step") {
  const auto o =
      run_binary({"env", "trace", "--env", "CartPole-v1", "--actions", "1,0", "--seed", "5"});
  REQUIRE(o.status == 0);
  const auto rows = lines(o.out);
  REQUIRE(rows.size() == 3);
  const nlohmann::json reset = nlohmann::json::parse(rows[0]);
  CHECK(reset["t"] == 0);
  CHECK(reset["reward"] == 0.0);
  CHECK(reset["terminated"] == false);
  CHECK(reset["truncated"] == false);
  // CartPole's observation is its state in float32: the reset row's obs is reset(5)'s state.
  REQUIRE(reset["obs"].size() == 4);
  for (int i = 0; i < 4; ++i)
    CHECK(reset["obs"][i].get<double>() == double(float(reset["state"][i].get<double>())));
  CHECK(nlohmann::json::parse(rows[1])["t"] == 1);
  CHECK(nlohmann::json::parse(rows[2])["t"] == 2);
  CHECK(nlohmann::json::parse(rows[1])["reward"] == 1.0);
}

TEST_CASE("env trace of a MuJoCo task from --qpos and --qvel: qpos, qvel and each reward term") {
  const auto o = run_binary({"env", "trace", "--env", "Hopper-v4", "--qpos", "0,1.25,0,0,0,0",
                             "--qvel", "0.5,0,0,0,0,0", "--actions", "0.5,-0.5,0.2,0.1,0.1,0.1"});
  REQUIRE(o.status == 0);
  const auto rows = lines(o.out);
  REQUIRE(rows.size() == 3);
  const nlohmann::json reset = nlohmann::json::parse(rows[0]);
  // Row 0 is the reset's state (noise around qpos0), before the given one applies.
  REQUIRE(reset["qpos"].size() == 6);
  REQUIRE(reset["qvel"].size() == 6);
  CHECK(reset["qpos"][1].get<double>() != 1.25);
  CHECK(reset["info"].empty());
  const nlohmann::json first = nlohmann::json::parse(rows[1]);
  // From rootx 0 at 0.5 m/s, one step of dt 0.008 moves it forward, and Gymnasium's info names
  // add up to the reward in its order: (forward + healthy) - ctrl.
  CHECK(first["qpos"][0].get<double>() > 0);
  const nlohmann::json& info = first["info"];
  CHECK(info["x_velocity"].get<double>() ==
        doctest::Approx(first["qpos"][0].get<double>() / 0.008).epsilon(1e-12));
  CHECK(first["reward"].get<double>() == (info["reward_forward"].get<double>() +
                                          info["reward_survive"].get<double>()) +
                                             info["reward_ctrl"].get<double>());
  CHECK(info["reward_ctrl"].get<double>() ==
        -1e-3 * (double(0.5f) * double(0.5f) + double(-0.5f) * double(-0.5f) +
                 double(0.2f) * double(0.2f)));
  CHECK(first["unstable"] == false);
  // The state a CartPole row holds has no qpos.
  const auto cp = run_binary({"env", "trace", "--env", "CartPole-v1", "--actions", "1"});
  CHECK(!nlohmann::json::parse(lines(cp.out)[1]).contains("qpos"));
}

TEST_CASE("env trace refuses a state it cannot set with exit status 2, naming what it takes") {
  const auto sizes = run_binary({"env", "trace", "--env", "Hopper-v4", "--qpos", "0,1.25",
                                 "--qvel", "0", "--actions", "0,0,0"});
  CHECK(sizes.status == 2);
  CHECK(sizes.err.find("Hopper-v4 takes --qpos of 6 values and --qvel of 6; got 2 and 1") !=
        std::string::npos);
  const auto classic = run_binary({"env", "trace", "--env", "CartPole-v1", "--qpos", "0",
                                   "--actions", "0"});
  CHECK(classic.status == 2);
  CHECK(classic.err.find("CartPole-v1 takes --state") != std::string::npos);
  const auto nan = run_binary({"env", "trace", "--env", "Hopper-v4", "--qpos", "0,nan,0,0,0,0",
                               "--qvel", "0,0,0,0,0,0", "--actions", "0,0,0"});
  CHECK(nan.status == 2);
  CHECK(nan.err.find("state value 1 is nan") != std::string::npos);
  const auto both = run_binary({"env", "trace", "--env", "Hopper-v4", "--state", "1",
                                "--qpos", "0,1.25,0,0,0,0", "--qvel", "0,0,0,0,0,0",
                                "--actions", "0,0,0"});
  CHECK(both.status == 2);
  const auto short_state = run_binary({"env", "trace", "--env", "CartPole-v1", "--state", "1,2",
                                       "--actions", "0"});
  CHECK(short_state.status == 2);
  CHECK(short_state.err.find("state has 2 values, expected 4") != std::string::npos);
}

TEST_CASE("env check says which check it skipped and why") {
  const auto o = run_binary({"env", "check", "--env", "Breakout-MinAtar"});
  REQUIRE(o.status == 0);
  const auto rows = lines(o.out);
  int skipped = 0;
  for (const std::string& row : rows)
    if (row.rfind("skip ", 0) == 0) {
      ++skipped;
      CHECK(row.find("the state round-trips") != std::string::npos);
      CHECK(row.find("Breakout-MinAtar does not expose its internal state") != std::string::npos);
    }
  CHECK(skipped == 1);
  REQUIRE(!rows.empty());
  CHECK(rows.back() == "Breakout-MinAtar: all 7 checks that apply passed; 1 skipped (see above)");
  // A classic control env runs all eight.
  const auto cp = run_binary({"env", "check", "--env", "CartPole-v1"});
  CHECK(cp.status == 0);
  CHECK(lines(cp.out).back() == "CartPole-v1: all 8 checks passed");
}

TEST_CASE("env trace takes a MuJoCo task's options, and a bad one is bad input (status 2)") {
  // Reacher-v4 at action_repeat=4: its 50 steps are 13 rows after the reset, the last truncated.
  std::string actions;
  for (int t = 0; t < 20; ++t) actions += std::string(t ? "," : "") + "0.5,-0.5";
  const auto o = run_binary(
      {"env", "trace", "--env", "Reacher-v4", "-o", "action_repeat=4", "--actions", actions});
  REQUIRE(o.status == 0);
  const auto rows = lines(o.out);
  REQUIRE(rows.size() == 14);
  CHECK(nlohmann::json::parse(rows.back())["truncated"] == true);
  const auto bad = run_binary(
      {"env", "trace", "--env", "Reacher-v4", "-o", "action_repeat=0", "--actions", "0,0"});
  CHECK(bad.status == 2);
  CHECK(bad.err.find("env option action_repeat=0: expected a whole number of repeats >= 1") !=
        std::string::npos);
  const auto unknown = run_binary({"env", "trace", "--env", "HalfCheetah-v4", "-o", "frame_skip=2",
                                   "--actions", "0,0,0,0,0,0"});
  CHECK(unknown.status == 2);
  CHECK(unknown.err.find("accepted: action_repeat, max_episode_steps") != std::string::npos);
}
