#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "envs/checker.hpp"
#include "envs/classic/cartpole.hpp"
#include "golden_trajectory.hpp"

using orthorl::envs::CartPole;
using orthorl::envs::StepResult;

namespace {
// The balancing linear policy of the reference file's case 21.
int balance(const std::vector<double>& s) {
  return 0.02 * s[0] + 0.1 * s[1] + s[2] + 0.5 * s[3] > 0 ? 1 : 0;
}
}  // namespace

TEST_CASE("CartPole-v1 reproduces Gymnasium's golden trajectories bit for bit") {
  const auto cases = orthorl::test::load_golden_cases("gymnasium_cartpole_v1_sample.jsonl");
  REQUIRE(cases.size() == 5);
  for (const auto& c : cases) {
    CAPTURE(c["case_id"].get<int>());
    CartPole env;
    const int exact = orthorl::test::replay_golden_case(env, c);
    CHECK(exact == c["num_steps"].get<int>());
  }
}

TEST_CASE("CartPole-v1 spaces are Gymnasium's") {
  CartPole env;
  CHECK(env.action_space().str() == "Discrete(2)");
  CHECK(env.observation_space().str() == "Box(4,) float32");
  CHECK(env.observation_space().high[0] == double(4.8f));
  CHECK(env.observation_space().high[2] == double(float(24 * std::numbers::pi / 360 * 2)));
  CHECK(std::isinf(env.observation_space().high[1]));
  CHECK(env.observation_space().low[3] == -env.observation_space().high[3]);
}

TEST_CASE("CartPole-v1 resets uniformly in [-0.05, 0.05] and the same seed repeats the state") {
  CartPole a, b;
  std::vector<float> oa(4), ob(4);
  a.reset(7, oa);
  b.reset(7, ob);
  CHECK(a.state() == b.state());
  for (int i = 0; i < 4; ++i) CHECK(oa[i] == float(a.state()[i]));
  // Unseeded resets continue the stream and stay in range.
  double lo = 1, hi = -1;
  for (int e = 0; e < 2000; ++e) {
    a.reset(std::nullopt, oa);
    for (double v : a.state()) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
  CHECK(lo >= -0.05);
  CHECK(hi < 0.05);
  CHECK(lo < -0.049);
  CHECK(hi > 0.049);
  b.reset(8, ob);
  CHECK(b.state() != CartPole().state());
}

TEST_CASE("CartPole-v1 termination is strict and judged on the state after the step") {
  CartPole env;
  std::vector<float> obs(4);
  env.reset(0, obs);
  // Exactly on the wall with no velocity: still alive, reward 1.
  env.set_state(std::vector<double>{2.4, 0.0, 0.0, 0.0});
  StepResult r = env.step(0, obs);
  CHECK(env.state()[0] == 2.4);
  CHECK_FALSE(r.terminated);
  // Past the wall: terminated, and the terminating step still pays 1.
  env.set_state(std::vector<double>{2.4, 0.1, 0.0, 0.0});
  r = env.step(1, obs);
  CHECK(r.terminated);
  CHECK_FALSE(r.truncated);
  CHECK(r.reward == 1.0);
  CHECK_THROWS_AS(env.step(0, obs), std::logic_error);
}

TEST_CASE("CartPole-v1 truncates on step 500, and a step can be both terminated and truncated") {
  CartPole env;
  std::vector<float> obs(4);
  env.reset(3, obs);
  int t = 0;
  StepResult r;
  while (t < 499) {
    r = env.step(balance(env.state()), obs);
    REQUIRE_FALSE(r.done());
    ++t;
  }
  SUBCASE("the 500th step of a balanced pole is truncated only") {
    r = env.step(balance(env.state()), obs);
    CHECK(r.truncated);
    CHECK_FALSE(r.terminated);
  }
  SUBCASE("the 500th step crossing the wall is both") {
    env.set_state(std::vector<double>{2.39, 1.0, 0.0, 0.0});
    r = env.step(1, obs);
    CHECK(r.truncated);
    CHECK(r.terminated);
    CHECK(r.reward == 1.0);
  }
  CHECK_THROWS_AS(env.step(0, obs), std::logic_error);
}

TEST_CASE("CartPole-v1 refuses bad states, bad actions and misuse with clear errors") {
  CartPole env;
  std::vector<float> obs(4);
  CHECK_THROWS_AS(env.step(0, obs), std::logic_error);
  CHECK_THROWS_AS(env.set_state(std::vector<double>{0, 0, 0, 0}), std::logic_error);
  env.reset(1, obs);
  const std::vector<double> before = env.state();
  CHECK_THROWS_WITH_AS(env.set_state(std::vector<double>{0, 0, 0}),
                       "CartPole-v1: state has 3 values, expected 4 (x, x_dot, theta, theta_dot)",
                       std::invalid_argument);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH_AS(env.set_state(std::vector<double>{0, 0, nan, 0}),
                       "CartPole-v1: state value theta is nan; a state must be finite",
                       std::invalid_argument);
  CHECK(env.state() == before);
  CHECK_THROWS_AS(env.step(2, obs), std::invalid_argument);
  CHECK_THROWS_AS(env.step(-1, obs), std::invalid_argument);
  std::vector<float> small(3);
  CHECK_THROWS_AS(env.step(0, small), std::invalid_argument);
  CHECK(env.state() == before);
  env.set_state(std::vector<double>{0, 0, 0, 1e200});
  CHECK_THROWS_AS(env.step(0, obs), std::invalid_argument);
}

TEST_CASE("CartPole-v1 passes the env checker") {
  CartPole env;
  for (const auto& r : orthorl::envs::check_env(env))
    CHECK_MESSAGE(r.ok, r.name << ": " << r.detail);
}
