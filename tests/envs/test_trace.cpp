#include <doctest/doctest.h>

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "countdown_env.hpp"
#include "envs/classic/cartpole.hpp"
#include "envs/classic/pendulum.hpp"
#include "envs/trace.hpp"
#include "golden_trajectory.hpp"
#include "tensor/error.hpp"

using orthorl::envs::CartPole;
using orthorl::envs::to_json;
using orthorl::envs::trace;

TEST_CASE("env trace writes the documented JSON object per row and stops at the episode's end") {
  // Reference case 33: from x = 2.4 exactly, two steps until termination, ten actions given.
  const auto cases = orthorl::test::load_golden_cases("gymnasium_cartpole_v1_sample.jsonl");
  const nlohmann::json* c = nullptr;
  for (const auto& k : cases)
    if (k["case_id"] == 33) c = &k;
  REQUIRE(c);
  CartPole env;
  const auto state = (*c)["initial_state"].get<std::vector<double>>();
  const auto actions = (*c)["actions"].get<std::vector<int>>();
  const auto steps = trace(env, state, actions);
  REQUIRE(steps.size() == 3);
  for (int t = 0; t < 2; ++t) {
    const std::string line = to_json(steps[t + 1]);
    CHECK(line.find('\n') == std::string::npos);
    const nlohmann::json j = nlohmann::json::parse(line);
    // Exactly the documented keys, with the reference's values, round-tripping exactly.
    std::vector<std::string> keys;
    for (auto it = j.begin(); it != j.end(); ++it) keys.push_back(it.key());
    CHECK(keys ==
          std::vector<std::string>{"obs", "reward", "state", "t", "terminated", "truncated"});
    CHECK(j["t"].is_number_integer());
    CHECK(j["t"] == t + 1);
    CHECK(j["state"].get<std::vector<double>>() == (*c)["state"][t].get<std::vector<double>>());
    CHECK(j["obs"].get<std::vector<double>>() == (*c)["obs"][t].get<std::vector<double>>());
    CHECK(j["reward"].is_number_float());
    CHECK(j["reward"] == 1.0);
    CHECK(j["terminated"] == (*c)["terminated"][t]);
    CHECK(j["truncated"] == false);
  }
  CHECK(to_json(steps[2]).find("\"reward\": 1.0, \"terminated\": true, \"truncated\": false}") !=
        std::string::npos);
}

TEST_CASE("env trace's first row is the reset observation of that seed, before --state applies") {
  // As Gymnasium's reset(seed): the observation and state of a fresh reset, reward 0, no flags.
  CartPole fresh, env;
  std::vector<float> obs(4);
  fresh.reset(5, obs);
  const auto steps = trace(env, std::vector<double>{0.1, 0.2, 0.03, -0.4}, std::vector<int>{1}, 5);
  REQUIRE(steps.size() == 2);
  CHECK(steps[0].t == 0);
  CHECK(steps[0].obs == obs);
  CHECK(steps[0].state == fresh.state());
  CHECK(steps[0].result.reward == 0);
  CHECK_FALSE(steps[0].result.done());
  CHECK(to_json(steps[0]).find("{\"t\": 0, ") == 0);
  // The given state replaces the reset's before the first step.
  CartPole replay;
  replay.reset(5, obs);
  replay.set_state(std::vector<double>{0.1, 0.2, 0.03, -0.4});
  replay.step(1, obs);
  CHECK(steps[1].t == 1);
  CHECK(steps[1].state == replay.state());
  CHECK(steps[1].obs == obs);
}

TEST_CASE("env trace writes 17 significant digits") {
  CartPole env;
  const std::vector<double> state = {0.1, 0.2, 0.03, -0.4};
  const auto steps = trace(env, state, std::vector<int>{1});
  REQUIRE(steps.size() == 2);
  const std::string line = to_json(steps[1]);
  char want[64];
  std::snprintf(want, sizeof want, "\"state\": [%.17g, ", steps[1].state[0]);
  CHECK(line.find(want) != std::string::npos);
  CHECK(std::string(want).size() > 20);
}

TEST_CASE("env trace refuses an action outside the space before stepping, and bad states") {
  CartPole env;
  CHECK_THROWS_WITH_AS(trace(env, {}, std::vector<int>{1, 0, 2}),
                       "CartPole-v1: action number 2 in the list: action 2 is outside "
                       "Discrete(2)",
                       orthorl::InputError);
  CHECK_THROWS_AS(trace(env, std::vector<double>{0, 0}, std::vector<int>{1}),
                  orthorl::InputError);
}

TEST_CASE("env trace of an env that keeps its state private writes an empty state") {
  orthorl::test::CountdownEnv env(3);
  const auto steps = trace(env, {}, std::vector<int>(10, 0), 4);
  REQUIRE(!steps.empty());
  CHECK(steps.size() <= 4);
  CHECK(steps.back().result.terminated);
  const nlohmann::json j = nlohmann::json::parse(to_json(steps[0]));
  CHECK(j["state"].empty());
  CHECK(j["obs"].size() == 2);
  CHECK_THROWS_AS(trace(env, std::vector<double>{1.0}, std::vector<int>{0}), orthorl::InputError);
}

TEST_CASE("env trace of a Box action space takes one action of numel floats after another") {
  orthorl::envs::Pendulum env, replay;
  const std::vector<float> u = {0.5f, -3.0f, 2.0f};
  const auto steps = trace(env, std::vector<double>{1.0, 0.0}, u, 2);
  REQUIRE(steps.size() == 4);
  // The same as stepping by hand; -3 is clipped to -2 by the env, as Gymnasium does.
  std::vector<float> obs(3);
  replay.reset(2, obs);
  replay.set_state(std::vector<double>{1.0, 0.0});
  for (size_t t = 0; t < 3; ++t) {
    const float ut = t == 1 ? -2.0f : u[t];
    const auto r = replay.step(std::span<const float>(&ut, 1), obs);
    CHECK(steps[t + 1].obs == obs);
    CHECK(steps[t + 1].state == replay.state());
    CHECK(steps[t + 1].result.reward == r.reward);
  }
  CHECK_THROWS_WITH_AS(trace(env, {}, std::vector<float>{0, std::nanf("")}),
                       "Pendulum-v1: action number 1 in the list: action element 0 = nan is not "
                       "finite; bounds [-2, 2]",
                       orthorl::InputError);
  CHECK_THROWS_AS(trace(env, {}, std::vector<int>{0}), orthorl::InputError);
  CartPole cartpole;
  CHECK_THROWS_AS(trace(cartpole, {}, std::vector<float>{0}), orthorl::InputError);
}
