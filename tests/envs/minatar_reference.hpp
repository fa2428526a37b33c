// The random-policy comparison with MinAtar's own figures (tests/data), shared by the games
// that have reference data: a z-test on the difference of the means with both standard errors.
#pragma once

#include <doctest/doctest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "envs/random_policy.hpp"

namespace orthorl::test {

inline void check_random_policy_against_minatar(envs::Env& env, const std::string& id) {
  std::ifstream in(ORTHORL_TEST_DATA "/minatar_random_policy_reference.json");
  REQUIRE(in.good());
  const nlohmann::json ref = nlohmann::json::parse(in).at(id);
  REQUIRE(ref.at("action_set") == "minimal");
  const envs::EpisodeStats s = envs::random_policy_stats(env, ref.at("episodes").get<int>(), 2024);
  const double z_return = (s.mean_return - ref.at("return_mean").get<double>()) /
                          std::hypot(s.sem_return, ref.at("return_sem").get<double>());
  const double z_length = (s.mean_length - ref.at("length_mean").get<double>()) /
                          std::hypot(s.sem_length, ref.at("length_sem").get<double>());
  INFO("return " << s.mean_return << " +- " << s.sem_return << ", length " << s.mean_length
                 << " +- " << s.sem_length);
  CHECK(std::abs(z_return) < 4);
  CHECK(std::abs(z_length) < 4);
}

}  // namespace orthorl::test
