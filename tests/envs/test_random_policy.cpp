#include <doctest/doctest.h>

#include <cmath>
#include <stdexcept>

#include "countdown_env.hpp"
#include "envs/classic/cartpole.hpp"
#include "envs/classic/pendulum.hpp"
#include "envs/random_policy.hpp"

using orthorl::envs::random_policy_stats;

TEST_CASE("random-policy statistics are the sample mean and std (ddof = 1) of whole episodes") {
  // Countdown episodes of length L pay 1 + 2 + ... + L; recompute from the same seed.
  orthorl::test::CountdownEnv env(5), replay(5);
  const auto s = random_policy_stats(env, 50, 8);
  std::vector<float> obs(2);
  double sum_l = 0, sum_r = 0, ss_l = 0;
  std::vector<int> lengths;
  for (int e = 0; e < 50; ++e) {
    if (e == 0) {
      replay.reset(8, obs);
    } else {
      replay.reset(std::nullopt, obs);
    }
    lengths.push_back(replay.length());
    sum_l += replay.length();
    sum_r += replay.length() * (replay.length() + 1) / 2.0;
  }
  const double mean_l = sum_l / 50;
  for (int l : lengths) ss_l += (l - mean_l) * (l - mean_l);
  CHECK(s.episodes == 50);
  CHECK(s.mean_length == doctest::Approx(mean_l).epsilon(1e-14));
  CHECK(s.mean_return == doctest::Approx(sum_r / 50).epsilon(1e-14));
  CHECK(s.std_length == doctest::Approx(std::sqrt(ss_l / 49)).epsilon(1e-14));
  CHECK(s.sem_length == doctest::Approx(s.std_length / std::sqrt(50.0)).epsilon(1e-14));
  CHECK(s.truncated_episodes == 0);
  CHECK_THROWS_AS(random_policy_stats(env, 0, 1), std::invalid_argument);
}

TEST_CASE("random-policy statistics repeat for a seed and differ between seeds") {
  orthorl::envs::CartPole a, b, c;
  const auto sa = random_policy_stats(a, 200, 1), sb = random_policy_stats(b, 200, 1),
             sc = random_policy_stats(c, 200, 2);
  CHECK(sa.mean_return == sb.mean_return);
  CHECK(sa.std_length == sb.std_length);
  CHECK(sa.mean_return != sc.mean_return);
}

TEST_CASE("CartPole-v1's random policy lasts about 22 steps, as Gymnasium's does") {
  // Gymnasium's CartPole-v1 under uniform random actions: mean episode length close to 22.
  orthorl::envs::CartPole env;
  const auto s = random_policy_stats(env, 2000, 0);
  CHECK(s.mean_return == s.mean_length);
  CHECK(s.mean_length > 20.5);
  CHECK(s.mean_length < 23.5);
  CHECK(s.truncated_episodes == 0);
}

TEST_CASE("Pendulum-v1's random torques run 200 steps an episode for about -1200") {
  // Uniform torques in [-2, 2] from the action space; Gymnasium's random Pendulum-v1 returns
  // lie around -1200 an episode.
  orthorl::envs::Pendulum env;
  const auto s = random_policy_stats(env, 200, 0);
  CHECK(s.mean_length == 200);
  CHECK(s.truncated_episodes == 200);
  CHECK(s.mean_return > -1500);
  CHECK(s.mean_return < -900);
}
