#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "envs/checker.hpp"
#include "envs/classic/acrobot.hpp"
#include "golden_trajectory.hpp"

using orthorl::envs::Acrobot;
using orthorl::envs::StepResult;

TEST_CASE("Acrobot-v1 reproduces Gymnasium's golden trajectories bit for bit") {
  const auto cases = orthorl::test::load_golden_cases("gymnasium_acrobot_v1_sample.jsonl");
  REQUIRE(cases.size() == 5);
  for (const auto& c : cases) {
    CAPTURE(c["case_id"].get<int>());
    Acrobot env;
    const int exact = orthorl::test::replay_golden_case(env, c);
    CHECK(exact == c["num_steps"].get<int>());
  }
}

TEST_CASE("Acrobot-v1 spaces are Gymnasium's") {
  Acrobot env;
  CHECK(env.action_space().str() == "Discrete(3)");
  CHECK(env.observation_space().str() == "Box(6,) float32");
  CHECK(env.observation_space().high[4] == double(float(4 * std::numbers::pi)));
  CHECK(env.observation_space().high[5] == double(float(9 * std::numbers::pi)));
  CHECK(env.observation_space().low[0] == -1.0);
}

TEST_CASE("Acrobot-v1 resets in [-0.1, 0.1] rounded to float32") {
  Acrobot env;
  std::vector<float> obs(6);
  double lo = 1, hi = -1;
  env.reset(11, obs);
  for (int e = 0; e < 2000; ++e) {
    for (double v : env.state()) {
      CHECK(v == double(float(v)));
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
    env.reset(std::nullopt, obs);
  }
  CHECK(lo >= -0.1);
  CHECK(hi <= 0.1);
  CHECK(lo < -0.099);
  CHECK(hi > 0.099);
  Acrobot again;
  again.reset(11, obs);
  Acrobot other;
  other.reset(12, obs);
  CHECK(again.state() != other.state());
}

TEST_CASE("Acrobot-v1 pays -1 per step and 0 on the terminating step") {
  Acrobot env;
  std::vector<float> obs(6);
  env.reset(0, obs);
  StepResult r = env.step(1, obs);
  CHECK(r.reward == -1.0);
  CHECK_FALSE(r.done());
  // Both links straight up: the tip is 2 above the pivot.
  env.set_state(std::vector<double>{std::numbers::pi, 0.0, 0.0, 0.0});
  r = env.step(1, obs);
  CHECK(r.terminated);
  CHECK(r.reward == 0.0);
  CHECK_THROWS_AS(env.step(1, obs), std::logic_error);
}

TEST_CASE("Acrobot-v1 wraps the angles and clamps the velocities after the step") {
  Acrobot env;
  std::vector<float> obs(6);
  env.reset(0, obs);
  env.set_state(std::vector<double>{3.0, -3.0, 12.0, -28.0});
  env.step(0, obs);
  const std::vector<double> s = env.state();
  CHECK(s[0] >= -std::numbers::pi);
  CHECK(s[0] <= std::numbers::pi);
  CHECK(s[1] >= -std::numbers::pi);
  CHECK(s[1] <= std::numbers::pi);
  CHECK(std::abs(s[2]) <= 4 * std::numbers::pi);
  CHECK(std::abs(s[3]) <= 9 * std::numbers::pi);
  CHECK(env.observation_space().contains(obs));
}

TEST_CASE("Acrobot-v1 truncates on step 500, and a step can be both terminated and truncated") {
  Acrobot env;
  std::vector<float> obs(6);
  env.reset(5, obs);
  for (int t = 0; t < 499; ++t) {
    // Hold the tip low so that the episode does not end by itself.
    env.set_state(std::vector<double>{0.0, 0.0, 0.0, 0.0});
    REQUIRE_FALSE(env.step(1, obs).done());
  }
  SUBCASE("hanging still on step 500 is truncated only") {
    const StepResult r = env.step(1, obs);
    CHECK(r.truncated);
    CHECK_FALSE(r.terminated);
    CHECK(r.reward == -1.0);
  }
  SUBCASE("reaching up on step 500 is both") {
    env.set_state(std::vector<double>{std::numbers::pi, 0.0, 0.0, 0.0});
    const StepResult r = env.step(1, obs);
    CHECK(r.truncated);
    CHECK(r.terminated);
    CHECK(r.reward == 0.0);
  }
}

TEST_CASE("Acrobot-v1 refuses bad states and actions with clear errors") {
  Acrobot env;
  std::vector<float> obs(6);
  env.reset(1, obs);
  CHECK_THROWS_WITH_AS(
      env.set_state(std::vector<double>{0, 0, 0, 0, 0}),
      "Acrobot-v1: state has 5 values, expected 4 (theta1, theta2, dtheta1, dtheta2)",
      std::invalid_argument);
  const double inf = std::numeric_limits<double>::infinity();
  CHECK_THROWS_WITH_AS(env.set_state(std::vector<double>{0, 0, 0, -inf}),
                       "Acrobot-v1: state value dtheta2 is -inf; a state must be finite",
                       std::invalid_argument);
  CHECK_THROWS_AS(env.step(3, obs), std::invalid_argument);
  // A state far outside the dynamics' range is refused rather than looping or going NaN.
  env.set_state(std::vector<double>{1e300, 0, 0, 0});
  CHECK_THROWS_AS(env.step(0, obs), std::invalid_argument);
  env.set_state(std::vector<double>{0, 0, 1e300, 1e300});
  CHECK_THROWS_AS(env.step(0, obs), std::invalid_argument);
}

TEST_CASE("Acrobot-v1 passes the env checker") {
  Acrobot env;
  for (const auto& r : orthorl::envs::check_env(env))
    CHECK_MESSAGE(r.ok, r.name << ": " << r.detail);
}
