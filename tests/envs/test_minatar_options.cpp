// The MinAtar family's env options (envs/minatar/minatar_options.hpp).
#include <doctest/doctest.h>

#include <string>
#include <vector>

#include "envs/minatar/minatar_options.hpp"
#include "tensor/error.hpp"

using orthorl::InputError;
using orthorl::envs::EnvOptions;
using orthorl::envs::minatar_options;

namespace {
orthorl::envs::MinAtarOptions parse(std::vector<std::string> kv) {
  return minatar_options("Breakout-MinAtar", EnvOptions::parse(kv));
}
}  // namespace

TEST_CASE("MinAtar options default to MinAtar's settings and parse from key=value strings") {
  const auto d = parse({});
  CHECK(d.sticky_action_prob == 0.1);
  CHECK(d.minimal_action_set);
  CHECK(d.difficulty_ramping);
  CHECK(d.max_episode_steps == 0);
  const auto o = parse({"sticky_action_prob=0.25", "actions=full", "difficulty_ramping=off",
                        "max_episode_steps=1000"});
  CHECK(o.sticky_action_prob == 0.25);
  CHECK_FALSE(o.minimal_action_set);
  CHECK_FALSE(o.difficulty_ramping);
  CHECK(o.max_episode_steps == 1000);
  CHECK(parse({"actions=full", "actions=minimal"}).minimal_action_set);
}

TEST_CASE(
    "an unknown MinAtar option lists the four MinAtar keys; bad values name what is accepted") {
  CHECK_THROWS_WITH_AS(parse({"sticky=0.1"}),
                       "unknown env option 'sticky' for Breakout-MinAtar; accepted: "
                       "sticky_action_prob, actions, difficulty_ramping, max_episode_steps",
                       InputError);
  CHECK_THROWS_WITH_AS(parse({"sticky_action_prob=1.5"}),
                       "env option sticky_action_prob=1.5: expected a probability in [0, 1]",
                       InputError);
  CHECK_THROWS_AS(parse({"sticky_action_prob=nan"}), InputError);
  CHECK_THROWS_AS(parse({"sticky_action_prob=0.1x"}), InputError);
  CHECK_THROWS_WITH_AS(parse({"actions=some"}), "env option actions=some: expected minimal or full",
                       InputError);
  CHECK_THROWS_AS(parse({"difficulty_ramping=maybe"}), InputError);
  CHECK_THROWS_AS(parse({"max_episode_steps=-1"}), InputError);
  CHECK_THROWS_AS(parse({"max_episode_steps=2.5"}), InputError);
  CHECK_THROWS_AS(parse({"max_episode_steps="}), InputError);
  // InputError is an invalid_argument, as callers that predate it catch.
  CHECK_THROWS_AS(parse({"actions=some"}), std::invalid_argument);
}
