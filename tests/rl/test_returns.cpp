#include <doctest/doctest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "rl/agents/returns.hpp"
#include "tensor/rng.hpp"

using namespace orthorl;
using namespace orthorl::rl;

namespace {

struct Rollout {
  int steps, envs;
  std::vector<float> rewards, values, final_values;
  std::vector<uint8_t> terminated, truncated;
  RolloutValues inputs() const { return {rewards, values, final_values, terminated, truncated}; }
};

// v'_t: the value of s_{t+1} after step t of env i (rl/agents/returns.hpp).
double next_of(const Rollout& r, size_t at) {
  if (r.terminated[at]) return 0;
  return r.truncated[at] ? r.final_values[at] : r.values[at + size_t(r.envs)];
}

std::vector<float> run_lambda(const Rollout& r, double gamma, double lambda) {
  std::vector<float> g(size_t(r.steps) * r.envs);
  lambda_returns(r.inputs(), r.steps, r.envs, gamma, lambda, g);
  return g;
}

// The forward view: G_t = (1 - lambda) sum_{n<h} lambda^(n-1) G^(n) + lambda^(h-1) G^(h), with
// G^(n) the n-step return bootstrapped from v'_{t+n-1} and h the steps to the end of the episode
// or of the rollout, in double.
double lambda_return_forward(const Rollout& r, int t, int i, double gamma, double lambda) {
  int h = 0;
  for (int u = t; u < r.steps; ++u) {
    ++h;
    const size_t at = size_t(u) * r.envs + i;
    if (r.terminated[at] || r.truncated[at]) break;
  }
  double total = 0, rewards = 0, discount = 1;
  for (int n = 1; n <= h; ++n) {
    const size_t at = size_t(t + n - 1) * r.envs + i;
    rewards += discount * r.rewards[at];
    discount *= gamma;
    const double g_n = rewards + discount * next_of(r, at);
    total += (n < h ? (1 - lambda) * std::pow(lambda, n - 1) : std::pow(lambda, h - 1)) * g_n;
  }
  return total;
}

std::vector<float> run_gae(const Rollout& r, double gamma, double lambda) {
  std::vector<float> adv(size_t(r.steps) * r.envs);
  gae(r.inputs(), r.steps, r.envs, gamma, lambda, adv);
  return adv;
}

// A_t as its definition's sum, sum_l (gamma lambda)^l delta_{t+l}, up to the end of the episode
// or of the rollout, in double.
double advantage_by_sum(const Rollout& r, int t, int i, double gamma, double lambda) {
  double a = 0, weight = 1;
  for (int u = t; u < r.steps; ++u) {
    const size_t at = size_t(u) * r.envs + i;
    double next = r.values[at + r.envs];
    if (r.truncated[at]) next = r.final_values[at];
    if (r.terminated[at]) next = 0;
    a += weight * (r.rewards[at] + gamma * next - r.values[at]);
    if (r.terminated[at] || r.truncated[at]) break;
    weight *= gamma * lambda;
  }
  return a;
}

}  // namespace

TEST_CASE("GAE of a hand-computed rollout: termination stops, truncation bootstraps") {
  // One env, T = 3, gamma = 0.5, lambda = 0.5 (gamma lambda = 0.25).
  // Step 0 continues, step 1 ends the episode, step 2 continues into the rollout's end.
  Rollout r{3, 1, {1, 2, 3}, {10, 20, 30, 40}, {0, 100, 0}, {0, 0, 0}, {0, 0, 0}};
  // Terminated at step 1: delta_1 = 2 - 20 = -18; delta_2 = 3 + 0.5 40 - 30 = -7;
  // delta_0 = 1 + 0.5 20 - 10 = 1. A_2 = -7, A_1 = -18, A_0 = 1 + 0.25 (-18) = -3.5.
  r.terminated = {0, 1, 0};
  auto a = run_gae(r, 0.5, 0.5);
  CHECK(a[0] == doctest::Approx(-3.5));
  CHECK(a[1] == doctest::Approx(-18));
  CHECK(a[2] == doctest::Approx(-7));
  // Truncated at step 1: delta_1 = 2 + 0.5 100 - 20 = 32 (V of the final observation, not of
  // the reset one, values[2] = 30); A_0 = 1 + 0.25 32 = 9.
  r.terminated = {0, 0, 0};
  r.truncated = {0, 1, 0};
  a = run_gae(r, 0.5, 0.5);
  CHECK(a[0] == doctest::Approx(9));
  CHECK(a[1] == doctest::Approx(32));
  CHECK(a[2] == doctest::Approx(-7));
  // Neither: delta_1 = 2 + 0.5 30 - 20 = -3; A_1 = -3 + 0.25 (-7) = -4.75;
  // A_0 = 1 + 0.25 (-4.75) = -0.1875.
  r.truncated = {0, 0, 0};
  a = run_gae(r, 0.5, 0.5);
  CHECK(a[0] == doctest::Approx(-0.1875));
  CHECK(a[1] == doctest::Approx(-4.75));
}

TEST_CASE("GAE gives a dropped step advantage 0 and nothing of it reaches the steps before") {
  // The rollout of the test above, truncated at step 1 with a final value of 100, and that step
  // dropped (an unstable simulation): A_1 = 0 instead of 32, so A_0 = delta_0 = 1 instead of 9.
  Rollout r{3, 1, {1, 2, 3}, {10, 20, 30, 40}, {0, 100, 0}, {0, 0, 0}, {0, 1, 0}};
  const std::vector<uint8_t> dropped = {0, 1, 0};
  RolloutValues in = r.inputs();
  in.dropped = dropped;
  std::vector<float> a(3);
  gae(in, 3, 1, 0.5, 0.5, a);
  CHECK(a[0] == doctest::Approx(1));
  CHECK(a[1] == 0);
  CHECK(a[2] == doctest::Approx(-7));
  // Without the mask the same rollout gives the truncation's values.
  CHECK(run_gae(r, 0.5, 0.5)[0] == doctest::Approx(9));
  // A mask of another size is refused.
  const std::vector<uint8_t> short_mask = {0, 1};
  in.dropped = short_mask;
  CHECK_THROWS_AS(gae(in, 3, 1, 0.5, 0.5, a), std::invalid_argument);
}

TEST_CASE("GAE equals its definition's discounted sum of TD errors on a random rollout") {
  const int steps = 37, envs = 5;
  Rng rng(7);
  Rollout r{steps, envs, {}, {}, {}, {}, {}};
  for (int i = 0; i < steps * envs; ++i) {
    r.rewards.push_back(float(rng.normal()));
    r.final_values.push_back(float(rng.normal()));
    const double u = rng.uniform();
    r.terminated.push_back(u < 0.08);
    r.truncated.push_back(u >= 0.08 && u < 0.14);
  }
  for (int i = 0; i < (steps + 1) * envs; ++i) r.values.push_back(float(rng.normal()));
  int ended = 0;
  for (int i = 0; i < steps * envs; ++i) ended += r.terminated[i] + r.truncated[i];
  REQUIRE(ended > 10);
  const auto a = run_gae(r, 0.99, 0.95);
  double worst = 0;
  for (int t = 0; t < steps; ++t)
    for (int i = 0; i < envs; ++i)
      worst = std::max(worst,
                       std::abs(a[size_t(t) * envs + i] - advantage_by_sum(r, t, i, 0.99, 0.95)));
  CHECK(worst < 1e-4);
}

TEST_CASE("lambda-returns of a hand-computed rollout, textbook recursion at the rollout's end") {
  // One env, T = 3, gamma = lambda = 0.5, v(s_0..s_3) = (10, 20, 30, 40).
  Rollout r{3, 1, {1, 2, 3}, {10, 20, 30, 40}, {0, 100, 0}, {0, 0, 0}, {0, 0, 0}};
  // No ends: G_2 = 3 + 0.5 40 = 23; G_1 = 2 + 0.5 (0.5 30 + 0.5 23) = 15.25 (purejaxql's
  // recursion bootstraps this step from v(s_3) = 40 and gets 17.75); G_0 = 1 + 0.5 (0.5 20 +
  // 0.5 15.25) = 9.8125.
  auto g = run_lambda(r, 0.5, 0.5);
  CHECK(g[0] == doctest::Approx(9.8125));
  CHECK(g[1] == doctest::Approx(15.25));
  CHECK(g[2] == doctest::Approx(23));
  // Terminated at step 1: G_1 = 2, G_0 = 1 + 0.5 (10 + 1) = 6.5.
  r.terminated = {0, 1, 0};
  g = run_lambda(r, 0.5, 0.5);
  CHECK(g[0] == doctest::Approx(6.5));
  CHECK(g[1] == doctest::Approx(2));
  CHECK(g[2] == doctest::Approx(23));
  // Truncated at step 1: G_1 = 2 + 0.5 100 = 52 (the final observation's value), G_0 = 1 + 0.5
  // (10 + 26) = 19.
  r.terminated = {0, 0, 0};
  r.truncated = {0, 1, 0};
  g = run_lambda(r, 0.5, 0.5);
  CHECK(g[0] == doctest::Approx(19));
  CHECK(g[1] == doctest::Approx(52));
}

TEST_CASE("lambda-returns equal the forward view's weighted n-step returns on a random rollout") {
  const int steps = 29, envs = 4;
  Rng rng(11);
  Rollout r{steps, envs, {}, {}, {}, {}, {}};
  for (int i = 0; i < steps * envs; ++i) {
    r.rewards.push_back(float(rng.normal()));
    r.final_values.push_back(float(rng.normal()));
    const double u = rng.uniform();
    r.terminated.push_back(u < 0.08);
    r.truncated.push_back(u >= 0.08 && u < 0.14);
  }
  for (int i = 0; i < (steps + 1) * envs; ++i) r.values.push_back(float(rng.normal()));
  for (double lambda : {0.0, 0.65, 1.0}) {
    CAPTURE(lambda);
    const auto g = run_lambda(r, 0.99, lambda);
    double worst = 0;
    for (int t = 0; t < steps; ++t)
      for (int i = 0; i < envs; ++i)
        worst = std::max(worst, std::abs(g[size_t(t) * envs + i] -
                                         lambda_return_forward(r, t, i, 0.99, lambda)));
    CHECK(worst < 1e-4);
  }
}

TEST_CASE(
    "the textbook lambda-returns differ from purejaxql's scan by one bootstrap, decaying back") {
  // purejaxql's pqn_minatar.py as ../shared/REFERENCES.md section 2.3 states it, without ends:
  // G_{T-1} = r_{T-1} + gamma q_T; then for t = T-2 .. 0 with carry q_next (first q_T, then the
  // stored q_t once G_t is computed): G_t = r_t + gamma q_next + gamma lambda (G_{t+1} - q_next).
  const int steps = 12;
  const double gamma = 0.99, lambda = 0.65;
  Rng rng(13);
  Rollout r{steps, 1, {}, {}, {}, {}, {}};
  for (int t = 0; t < steps; ++t) {
    r.rewards.push_back(float(rng.normal()));
    r.final_values.push_back(0);
    r.terminated.push_back(0);
    r.truncated.push_back(0);
  }
  for (int t = 0; t <= steps; ++t) r.values.push_back(float(rng.normal()));
  std::vector<double> scan(steps);
  scan[steps - 1] = r.rewards[steps - 1] + gamma * r.values[steps];
  double q_next = r.values[steps];
  for (int t = steps - 2; t >= 0; --t) {
    scan[size_t(t)] =
        r.rewards[size_t(t)] + gamma * q_next + gamma * lambda * (scan[size_t(t + 1)] - q_next);
    q_next = r.values[size_t(t)];
  }
  // The two agree at T - 1; at T - 2 they differ by gamma (1 - lambda) (q_{T-1} - q_T), and that
  // difference reaches step t weighted by (gamma lambda)^(T - 2 - t).
  const auto g = run_lambda(r, gamma, lambda);
  CHECK(g[steps - 1] == doctest::Approx(scan[steps - 1]).epsilon(1e-6));
  const double gap = gamma * (1 - lambda) * (double(r.values[steps - 1]) - r.values[steps]);
  REQUIRE(std::abs(gap) > 0.01);
  for (int t = steps - 2; t >= 0; --t) {
    CAPTURE(t);
    CHECK(g[size_t(t)] - scan[size_t(t)] ==
          doctest::Approx(gap * std::pow(gamma * lambda, steps - 2 - t)).epsilon(1e-4).scale(1));
  }
}

TEST_CASE("GAE and lambda-returns refuse arrays of the wrong size") {
  Rollout r{3, 1, {1, 2, 3}, {10, 20, 30}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}};  // values short
  std::vector<float> adv(3);
  CHECK_THROWS_AS(gae(r.inputs(), 3, 1, 0.99, 0.95, adv), std::invalid_argument);
  CHECK_THROWS_AS(lambda_returns(r.inputs(), 3, 1, 0.99, 0.65, adv), std::invalid_argument);
}
