// The checks every MinAtar game's test runs the same way: the env checker on the full action set
// (the registry's test runs it on the default, minimal set), and random play on an action set,
// where each game adds its own per-step checks of the observation.
#pragma once

#include <doctest/doctest.h>

#include <optional>
#include <stdexcept>
#include <vector>

#include "envs/checker.hpp"
#include "envs/minatar/minatar_env.hpp"
#include "tensor/rng.hpp"

namespace orthorl::test {

template <typename Game>
void check_full_action_set(const envs::CheckOptions& options = {}) {
  envs::MinAtarOptions o;
  o.minimal_action_set = false;
  Game env{o};
  for (const envs::CheckResult& r : envs::check_env(env, options))
    CHECK_MESSAGE(r.ok, r.name << ": " << r.detail);
}

struct RandomPlay {
  int episodes = 0;  // ended by termination (MinAtar's games never truncate by default)
  double reward = 0;
};

// `steps` uniform-random actions from reset(5) on the given action set. Every observation lies
// in the space and is binary, every reward a non-negative whole number, and no step truncates;
// each(env, obs, result) adds the game's own checks. A finished episode refuses a step until the
// reset that follows it, as does a fresh env; out-of-range actions are refused.
template <typename Game, typename Each>
RandomPlay random_play(bool minimal_action_set, int steps, Each each) {
  envs::MinAtarOptions o;
  o.minimal_action_set = minimal_action_set;
  Game env{o};
  std::vector<float> obs(size_t(env.observation_space().numel()));
  CHECK_THROWS_AS(env.step(0, obs), std::logic_error);
  Rng actions(3, Rng::kStreamAgent);
  env.reset(5, obs);
  RandomPlay play;
  for (int t = 0; t < steps; ++t) {
    const auto r = env.step(int(actions.integer(uint64_t(env.action_space().n))), obs);
    REQUIRE(env.observation_space().contains(obs));
    bool binary = true;
    for (float v : obs) binary = binary && (v == 0.0f || v == 1.0f);
    REQUIRE(binary);
    REQUIRE(r.reward >= 0);
    REQUIRE(r.reward == double(int(r.reward)));
    REQUIRE_FALSE(r.truncated);
    each(env, obs, r);
    play.reward += r.reward;
    if (r.done()) {
      ++play.episodes;
      CHECK_THROWS_AS(env.step(0, obs), std::logic_error);
      env.reset(std::nullopt, obs);
    }
  }
  CHECK_THROWS_AS(env.step(-1, obs), std::invalid_argument);
  CHECK_THROWS_AS(env.step(env.action_space().n, obs), std::invalid_argument);
  return play;
}

}  // namespace orthorl::test
