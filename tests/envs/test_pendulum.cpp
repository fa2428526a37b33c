// Pendulum-v1 (envs/classic/pendulum.hpp). There is no golden file from Gymnasium for it; a step
// is checked against the documented formulas evaluated here in NumPy's types (float64 state,
// float32 torque), and this file is compiled with -ffp-contract=off like the env, so that both
// round every operation alike.
#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "envs/checker.hpp"
#include "envs/classic/pendulum.hpp"
#include "tensor/rng.hpp"

using orthorl::Rng;
using orthorl::envs::Pendulum;
using orthorl::envs::StepResult;

namespace {
constexpr double kPi = 3.141592653589793;

// A step of a pendulum set to (theta, theta_dot), with torque u.
struct Stepped {
  StepResult r;
  std::vector<double> state;
  std::vector<float> obs = std::vector<float>(3);
};
Stepped step_from(double theta, double theta_dot, float u) {
  Pendulum env;
  Stepped s;
  env.reset(0, s.obs);
  env.set_state(std::vector<double>{theta, theta_dot});
  const std::vector<float> action = {u};
  s.r = env.step(std::span<const float>(action), s.obs);
  s.state = env.state();
  return s;
}

// The documented step: the cost of the state before the step, then the speed, then the angle.
Stepped by_hand(double th, double thdot, float u) {
  double normalized = std::fmod(th + kPi, 2 * kPi);
  if (normalized < 0) normalized += 2 * kPi;
  normalized -= kPi;
  const float torque_cost = 0.001f * (u * u);
  const double cost = normalized * normalized + 0.1 * (thdot * thdot) + double(torque_cost);
  double new_thdot = thdot + (3 * 10.0 / (2 * 1.0) * std::sin(th) + double(3.0f * u)) * 0.05;
  new_thdot = std::min(std::max(new_thdot, -8.0), 8.0);
  const double new_th = th + new_thdot * 0.05;
  Stepped s;
  s.r.reward = -cost;
  s.state = {new_th, new_thdot};
  s.obs = {float(std::cos(new_th)), float(std::sin(new_th)), float(new_thdot)};
  return s;
}

void check_same(const Stepped& a, const Stepped& b) {
  CHECK(a.r.reward == b.r.reward);
  CHECK(a.state == b.state);
  CHECK(a.obs == b.obs);
  CHECK(a.r.terminated == b.r.terminated);
}
}  // namespace

TEST_CASE("Pendulum-v1 spaces are Gymnasium's") {
  Pendulum env;
  CHECK(env.id() == "Pendulum-v1");
  CHECK(env.observation_space().str() == "Box(3,) float32");
  CHECK(env.observation_space().bounds_str() == "low [-1, -1, -8], high [1, 1, 8]");
  CHECK(env.action_space().str() == "Box(1,) float32");
  CHECK(env.action_space().bounds_str() == "[-2, 2]");
}

TEST_CASE("Pendulum-v1 resets theta ~ U(-pi, pi), then theta_dot ~ U(-1, 1), from Rng(seed)") {
  Pendulum env;
  std::vector<float> obs(3);
  for (uint64_t seed = 0; seed < 20; ++seed) {
    env.reset(seed, obs);
    Rng replica(seed);
    const double th = replica.uniform(-kPi, kPi), thdot = replica.uniform(-1, 1);
    CHECK(env.state() == std::vector<double>{th, thdot});
    CHECK(obs == std::vector<float>{float(std::cos(th)), float(std::sin(th)), float(thdot)});
  }
}

TEST_CASE("a Pendulum-v1 step matches the documented formulas computed by hand") {
  check_same(step_from(1.0, -0.5, 0.7f), by_hand(1.0, -0.5, 0.7f));
  check_same(step_from(-2.9, 3.25, -1.3f), by_hand(-2.9, 3.25, -1.3f));
  // Angles outside [-pi, pi) are normalized in the cost with the floored mod, never wrapped.
  for (double th : {7.0, -4.0, -13.5, kPi, -kPi}) {
    CAPTURE(th);
    const Stepped s = step_from(th, 0.0, 0.0f);
    check_same(s, by_hand(th, 0.0, 0.0f));
    CHECK(s.r.reward >= -(kPi * kPi));
  }
  CHECK(step_from(0.0, 0.0, 0.0f).r.reward == 0.0);
  CHECK(step_from(-4.0, 0.0, 0.0f).state[0] < -kPi);  // the state is never wrapped
}

TEST_CASE("Pendulum-v1 clips the torque into [-2, 2] and the speed into [-8, 8], as Gymnasium") {
  // A torque beyond the bounds acts as the bound, in the dynamics and in the cost.
  check_same(step_from(0.5, 1.0, 5.0f), step_from(0.5, 1.0, 2.0f));
  check_same(step_from(0.5, 1.0, -1e30f), step_from(0.5, 1.0, -2.0f));
  CHECK(step_from(0.5, 1.0, 2.5f).r.reward != step_from(0.5, 1.0, 1.5f).r.reward);
  // The new speed is clipped before the angle moves with it.
  const Stepped fast = step_from(kPi / 2, 7.9, 2.0f);
  CHECK(fast.state[1] == 8.0);
  CHECK(fast.state[0] == kPi / 2 + 8.0 * 0.05);
  check_same(fast, by_hand(kPi / 2, 7.9, 2.0f));
  CHECK(step_from(-kPi / 2, -7.9, -2.0f).state[1] == -8.0);
}

TEST_CASE("Pendulum-v1 refuses a torque that is not finite, another size or an index, unchanged") {
  Pendulum env;
  std::vector<float> obs(3);
  const std::vector<float> nan = {std::numeric_limits<float>::quiet_NaN()};
  CHECK_THROWS_AS(env.step(std::span<const float>(nan), obs), std::logic_error);  // before reset
  env.reset(3, obs);
  const std::vector<double> before = env.state();
  CHECK_THROWS_WITH_AS(env.step(std::span<const float>(nan), obs),
                       "Pendulum-v1: action element 0 = nan is not finite; bounds [-2, 2]",
                       std::invalid_argument);
  const std::vector<float> inf = {std::numeric_limits<float>::infinity()}, two = {0, 0};
  CHECK_THROWS_AS(env.step(std::span<const float>(inf), obs), std::invalid_argument);
  CHECK_THROWS_WITH_AS(env.step(std::span<const float>(two), obs),
                       "Pendulum-v1: an action of 2 floats for Box(1,) float32; expected 1",
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(env.step(std::span<const float>(), obs),
                       "Pendulum-v1: an action of 0 floats for Box(1,) float32; expected 1",
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(env.step(1, obs),
                       "Pendulum-v1: a Discrete action 1 for Box(1,) float32; expected 1 floats",
                       std::invalid_argument);
  std::vector<float> small(2);
  const std::vector<float> zero = {0};
  CHECK_THROWS_AS(env.step(std::span<const float>(zero), small), std::invalid_argument);
  CHECK(env.state() == before);
  CHECK_THROWS_AS(env.set_state(std::vector<double>{0, std::nan("")}), std::invalid_argument);
  CHECK_THROWS_AS(env.set_state(std::vector<double>{0}), std::invalid_argument);
  CHECK(env.state() == before);
}

TEST_CASE("Pendulum-v1 never terminates and truncates on step 200") {
  Pendulum env;
  std::vector<float> obs(3);
  env.reset(8, obs);
  const std::vector<float> u = {1.0f};
  for (int t = 1; t <= 200; ++t) {
    const StepResult r = env.step(std::span<const float>(u), obs);
    REQUIRE_FALSE(r.terminated);
    REQUIRE(r.truncated == (t == 200));
    REQUIRE(env.observation_space().contains(obs));
    REQUIRE(r.reward <= 0);
  }
  CHECK_THROWS_AS(env.step(std::span<const float>(u), obs), std::logic_error);
  env.reset(std::nullopt, obs);
  CHECK_NOTHROW(env.step(std::span<const float>(u), obs));
}

TEST_CASE("Pendulum-v1 passes the env checker") {
  Pendulum env;
  for (const auto& r : orthorl::envs::check_env(env))
    CHECK_MESSAGE(r.ok, r.name << ": " << r.detail);
}
