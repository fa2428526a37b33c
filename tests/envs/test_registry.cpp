#include <doctest/doctest.h>

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include "envs/checker.hpp"
#include "envs/registry.hpp"

using orthorl::envs::EnvOptions;
using orthorl::envs::make;
using orthorl::envs::registered_ids;

TEST_CASE("the registry makes every registered id, classic control first") {
  const auto ids = registered_ids();
  REQUIRE(ids.size() >= 2);
  CHECK(ids[0] == "CartPole-v1");
  CHECK(ids[1] == "Acrobot-v1");
  for (const std::string& id : ids) CHECK(make(id)->id() == id);
  CHECK(make("CartPole-v1")->action_space().str() == "Discrete(2)");
  CHECK(make("Acrobot-v1")->observation_space().str() == "Box(6,) float32");
}

TEST_CASE("every registered env passes the env checker") {
  for (const std::string& id : registered_ids()) {
    CAPTURE(id);
    auto env = make(id);
    for (const auto& r : orthorl::envs::check_env(*env))
      CHECK_MESSAGE(r.ok, id << ": " << r.name << ": " << r.detail);
  }
}

TEST_CASE("an unknown id is refused with the list of known ids") {
  std::string known;
  for (const std::string& id : registered_ids()) known += (known.empty() ? "" : ", ") + id;
  CHECK_THROWS_WITH_AS(make("CartPole-v0"), ("unknown env 'CartPole-v0'; known: " + known).c_str(),
                       std::invalid_argument);
}

TEST_CASE("env options default to MinAtar's settings and parse from key=value strings") {
  const auto d = EnvOptions{}.minatar();
  CHECK(d.sticky_action_prob == 0.1);
  CHECK(d.minimal_action_set);
  CHECK(d.difficulty_ramping);
  CHECK(d.max_episode_steps == 0);
  CHECK(EnvOptions{}.given().empty());
  const std::vector<std::string> kv = {"sticky_action_prob=0.25", "actions=full",
                                       "difficulty_ramping=off", "max_episode_steps=1000"};
  const auto o = EnvOptions::parse(kv).minatar();
  CHECK(o.sticky_action_prob == 0.25);
  CHECK_FALSE(o.minimal_action_set);
  CHECK_FALSE(o.difficulty_ramping);
  CHECK(o.max_episode_steps == 1000);
  CHECK(EnvOptions::parse(kv).given().size() == 4);
}

TEST_CASE("unknown env options and bad values are refused with clear errors") {
  auto parse = [](std::string kv) { return EnvOptions::parse(std::vector<std::string>{kv}); };
  CHECK_THROWS_WITH_AS(parse("sticky=0.1"),
                       "unknown env option 'sticky'; accepted: sticky_action_prob, actions, "
                       "difficulty_ramping, max_episode_steps",
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(parse("sticky_action_prob=1.5"),
                       "env option sticky_action_prob=1.5: expected a probability in [0, 1]",
                       std::invalid_argument);
  CHECK_THROWS_AS(parse("sticky_action_prob=nan"), std::invalid_argument);
  CHECK_THROWS_AS(parse("sticky_action_prob=0.1x"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(parse("actions=some"), "env option actions=some: expected minimal or full",
                       std::invalid_argument);
  CHECK_THROWS_AS(parse("difficulty_ramping=maybe"), std::invalid_argument);
  CHECK_THROWS_AS(parse("max_episode_steps=-1"), std::invalid_argument);
  CHECK_THROWS_AS(parse("max_episode_steps=2.5"), std::invalid_argument);
  CHECK_THROWS_AS(parse("max_episode_steps"), std::invalid_argument);
}

TEST_CASE("a MinAtar-only option passed to classic control is an error naming it") {
  EnvOptions o;
  o.set("sticky_action_prob", "0");
  CHECK_THROWS_WITH_AS(make("CartPole-v1", o),
                       "env option sticky_action_prob applies to the MinAtar games only, not to "
                       "CartPole-v1",
                       std::invalid_argument);
  CHECK_THROWS_AS(make("Acrobot-v1", EnvOptions::parse(std::vector<std::string>{"actions=full"})),
                  std::invalid_argument);
}
