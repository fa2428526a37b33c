// The random-policy comparison with MinAtar's own figures (tests/data), shared by the five games:
// a z-test on the difference of the means with both standard errors, per action set.
#pragma once

#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "envs/random_policy.hpp"
#include "envs/registry.hpp"

namespace orthorl::test {

// (a - b) / sqrt(sa^2 + sb^2). With no sampling error on either side (Freeway's episodes all
// last 2501 steps) the means must agree exactly: 0 if they do, infinite if not.
inline double z_score(double a, double sa, double b, double sb) {
  const double se = std::hypot(sa, sb);
  if (se == 0) return a == b ? 0.0 : std::numeric_limits<double>::infinity();
  return (a - b) / se;
}

// The uniform-random policy on `id` made with `action_set` ("minimal" or "full"), as many
// episodes as the reference has, against the reference's return and length: |z| < 4 for both.
inline void check_random_policy_against_minatar(const std::string& id,
                                                const std::string& action_set,
                                                uint64_t seed = 2024) {
  std::ifstream in(ORTHORL_TEST_DATA "/minatar_random_policy_reference.json");
  REQUIRE(in.good());
  const nlohmann::json ref = nlohmann::json::parse(in).at(id).at(action_set);
  REQUIRE(ref.at("action_set") == action_set);
  const std::vector<std::string> options = {"actions=" + action_set};
  const envs::EnvPtr env = envs::make(id, envs::EnvOptions::parse(options));
  const envs::EpisodeStats s = envs::random_policy_stats(*env, ref.at("episodes").get<int>(), seed);
  const double z_return = z_score(s.mean_return, s.sem_return, ref.at("return_mean").get<double>(),
                                  ref.at("return_sem").get<double>());
  const double z_length = z_score(s.mean_length, s.sem_length, ref.at("length_mean").get<double>(),
                                  ref.at("length_sem").get<double>());
  INFO(id << " " << action_set << ": return " << s.mean_return << " +- " << s.sem_return << " (z "
          << z_return << "), length " << s.mean_length << " +- " << s.sem_length << " (z "
          << z_length << ")");
  CHECK(std::abs(z_return) < 4);
  CHECK(std::abs(z_length) < 4);
}

}  // namespace orthorl::test
