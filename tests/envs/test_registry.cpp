#include <doctest/doctest.h>

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include "envs/checker.hpp"
#include "envs/registry.hpp"
#include "tensor/error.hpp"
#include "tensor/rng.hpp"

using orthorl::InputError;
using orthorl::Rng;
using orthorl::envs::EnvOptions;
using orthorl::envs::make;
using orthorl::envs::registered_ids;

TEST_CASE("the registry makes every registered id, classic control first") {
  const auto ids = registered_ids();
  REQUIRE(ids.size() == 14);
  CHECK(ids[0] == "CartPole-v1");
  CHECK(ids[1] == "Acrobot-v1");
  CHECK(ids[2] == "Pendulum-v1");
  for (const std::string& id : ids) CHECK(make(id)->id() == id);
  CHECK(make("CartPole-v1")->action_space().str() == "Discrete(2)");
  CHECK(make("Acrobot-v1")->observation_space().str() == "Box(6,) float32");
  CHECK(make("Pendulum-v1")->action_space().str() == "Box(1,) float32");
}

TEST_CASE("every registered env passes the env checker") {
  for (const std::string& id : registered_ids()) {
    CAPTURE(id);
    auto env = make(id);
    for (const auto& r : orthorl::envs::check_env(*env))
      CHECK_MESSAGE(r.ok, id << ": " << r.name << ": " << r.detail);
  }
}

TEST_CASE("every registered env restores its snapshot and continues bit for bit") {
  for (const std::string& id : registered_ids()) {
    CAPTURE(id);
    auto env = make(id), copy = make(id);
    const orthorl::envs::Space& space = env->action_space();
    std::vector<float> obs(env->observation_space().numel()), box(size_t(space.numel()));
    // A snapshot mid-run, then the same 300 actions on the original and on a restored copy.
    Rng actions(5, Rng::kStreamAgent);
    env->reset(5, obs);
    for (int t = 0; t < 100; ++t)
      if (env->step(space.sample(actions, box), obs).done()) env->reset(std::nullopt, obs);
    const std::string snap = env->snapshot();
    copy->restore(snap);
    CHECK(copy->snapshot() == snap);
    std::vector<float> a(obs.size()), b(obs.size());
    int mismatches = 0;
    for (int t = 0; t < 300; ++t) {
      const orthorl::envs::ActionView action = space.sample(actions, box);
      const auto ra = env->step(action, a), rb = copy->step(action, b);
      mismatches += a != b || ra.reward != rb.reward || ra.terminated != rb.terminated ||
                    ra.truncated != rb.truncated;
      if (ra.done()) env->reset(std::nullopt, a);
      if (rb.done()) copy->reset(std::nullopt, b);
    }
    CHECK(mismatches == 0);
    // Also before the first reset.
    auto fresh = make(id);
    copy->restore(fresh->snapshot());
    CHECK(copy->snapshot() == fresh->snapshot());
  }
}

TEST_CASE("an unknown id is refused as bad input with the list of known ids") {
  std::string known;
  for (const std::string& id : registered_ids()) known += (known.empty() ? "" : ", ") + id;
  CHECK_THROWS_WITH_AS(make("CartPole-v0"), ("unknown env 'CartPole-v0'; known: " + known).c_str(),
                       InputError);
}

TEST_CASE("each env family checks its own options: MinAtar's four keys, none for classic control") {
  const auto options = [](std::vector<std::string> kv) { return EnvOptions::parse(kv); };
  CHECK_FALSE(make("Breakout-MinAtar", options({"actions=full"}))->action_space().n == 3);
  CHECK_THROWS_WITH_AS(make("Seaquest-MinAtar", options({"gravity=9.8"})),
                       "unknown env option 'gravity' for Seaquest-MinAtar; accepted: "
                       "sticky_action_prob, actions, difficulty_ramping, max_episode_steps",
                       InputError);
  CHECK_THROWS_WITH_AS(make("CartPole-v1", options({"sticky_action_prob=0"})),
                       "unknown env option 'sticky_action_prob' for CartPole-v1, which takes none",
                       InputError);
  for (const char* id : {"Acrobot-v1", "Pendulum-v1"})
    CHECK_THROWS_AS(make(id, options({"actions=full"})), InputError);
  CHECK_THROWS_AS(make("Breakout-MinAtar", options({"sticky_action_prob=2"})), InputError);
}
