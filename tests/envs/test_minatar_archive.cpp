// MinAtar checkpoints (MinAtarEnv::archive, envs/minatar/minatar_archive.hpp): for each of the
// five games with sticky actions on, a restored env continues the original's trajectory bit for
// bit, equal states give equal bytes, every state a random run reaches restores (ended episodes
// included), and bad bytes are refused with RunError, a message and no change to the env.
#include <doctest/doctest.h>

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "archive_edit.hpp"
#include "envs/classic/cartpole.hpp"
#include "envs/minatar/breakout.hpp"
#include "envs/minatar/seaquest.hpp"
#include "envs/registry.hpp"
#include "tensor/error.hpp"
#include "tensor/rng.hpp"

namespace {

using orthorl::Rng;
using orthorl::RunError;
using orthorl::envs::Breakout;
using orthorl::envs::BreakoutState;
using orthorl::envs::CartPole;
using orthorl::envs::Env;
using orthorl::envs::EnvOptions;
using orthorl::envs::EnvPtr;
using orthorl::envs::make;
using orthorl::envs::MinAtarOptions;
using orthorl::envs::Seaquest;
using orthorl::envs::SeaquestEntity;
using orthorl::envs::SeaquestState;
using orthorl::envs::StepResult;
using orthorl::test::with_field;
using Obs = std::vector<float>;

const char* const kGames[] = {"Breakout-MinAtar", "SpaceInvaders-MinAtar", "Freeway-MinAtar",
                              "Asterix-MinAtar", "Seaquest-MinAtar"};

// Append n values' bytes.
template <typename T>
void add(std::string& out, const T* p, size_t n) {
  out.append(reinterpret_cast<const char*>(p), n * sizeof(T));
}

// What a run of steps produced: every observation, reward and flag as bytes, and its episodes.
struct Trace {
  std::string bytes;
  int episodes = 0;
};

// Step env with the agent actions given, resetting (no seed: the stream continues) when an
// episode ends.
Trace play(Env& env, const std::vector<int>& actions) {
  Obs obs(env.observation_space().numel());
  Trace t;
  for (int a : actions) {
    const StepResult r = env.step(a, obs);
    add(t.bytes, obs.data(), obs.size());
    add(t.bytes, &r.reward, 1);
    t.bytes += char(r.terminated);
    t.bytes += char(r.truncated);
    if (r.done()) {
      ++t.episodes;
      env.reset(std::nullopt, obs);
      add(t.bytes, obs.data(), obs.size());
    }
  }
  return t;
}

// n uniformly random agent actions.
std::vector<int> random_actions(const Env& env, int n, uint64_t seed) {
  Rng rng(seed, Rng::kStreamAgent);
  std::vector<int> a(n);
  for (int& x : a) x = int(rng.integer(uint64_t(env.action_space().n)));
  return a;
}

// A game with default options (sticky actions on), reset with seed and played randomly.
EnvPtr played(const std::string& id, uint64_t seed, int steps) {
  EnvPtr env = make(id);
  Obs obs(env->observation_space().numel());
  env->reset(seed, obs);
  play(*env, random_actions(*env, steps, seed));
  return env;
}

// No sticky actions, so that two envs given different actions execute them.
MinAtarOptions exact() {
  MinAtarOptions o;
  o.sticky_action_prob = 0;
  return o;
}

}  // namespace

TEST_CASE("a restored MinAtar game continues the original's trajectory bit for bit") {
  int episodes = 0;
  for (const char* id : kGames) {
    CAPTURE(id);
    EnvPtr env = played(id, 11, 400);
    const std::string snap = env->snapshot();
    const std::string picture = env->render();
    const std::vector<int> actions = random_actions(*env, 1000, 12);
    const Trace original = play(*env, actions);
    episodes += original.episodes;

    // Into a fresh env of the same id: the same state, then the same steps.
    EnvPtr fresh = make(id);
    fresh->restore(snap);
    CHECK(fresh->snapshot() == snap);
    CHECK(fresh->render() == picture);
    CHECK(play(*fresh, actions).bytes == original.bytes);

    // Into the original, which has moved on since.
    env->restore(snap);
    CHECK(env->snapshot() == snap);
    CHECK(play(*env, actions).bytes == original.bytes);

    // Not vacuous: other actions from the same snapshot give another trajectory.
    env->restore(snap);
    CHECK(play(*env, random_actions(*env, 1000, 13)).bytes != original.bytes);
  }
  // The continuations cross episode ends, so resets after a restore are covered too.
  CHECK(episodes > 10);
}

TEST_CASE("MinAtar snapshots of equally played envs are equal bytes, of others not") {
  for (const char* id : kGames) {
    CAPTURE(id);
    const std::string a = played(id, 5, 300)->snapshot();
    CHECK(played(id, 5, 300)->snapshot() == a);
    CHECK(played(id, 6, 300)->snapshot() != a);
  }
}

TEST_CASE("every state of a long random MinAtar run restores, ended episodes included") {
  for (const char* id : kGames) {
    CAPTURE(id);
    EnvPtr env = make(id), copy = make(id);
    Obs obs(env->observation_space().numel());
    env->reset(3, obs);
    int mismatches = 0, ended = 0;
    for (int a : random_actions(*env, 3000, 3)) {
      const StepResult r = env->step(a, obs);
      const std::string snap = env->snapshot();
      copy->restore(snap);
      mismatches += copy->snapshot() != snap;
      if (r.done()) {
        // The restored copy has ended as well.
        CHECK_THROWS_AS(copy->step(0, obs), std::logic_error);
        ++ended;
        env->reset(std::nullopt, obs);
      }
    }
    CHECK(mismatches == 0);
    CHECK(ended >= 1);  // Freeway's one episode ends at step 2501
  }
}

TEST_CASE("a Seaquest sub out of oxygen under water ends with oxygen -2, which restores") {
  // MinAtar's oxygen test comes before the step's breath: at -1 the episode ends, at -2.
  Seaquest env{exact()};
  Obs obs(1000);
  env.reset(1, obs);
  SeaquestState s;
  s.sub_x = 4;
  s.sub_y = 4;
  s.diver_count = 1;
  s.surface = false;
  s.oxygen = 0;
  env.set_game_state(s);
  CHECK_FALSE(env.step(0, obs).terminated);
  CHECK(env.step(0, obs).terminated);
  REQUIRE(env.game_state().oxygen == -2);
  Seaquest copy{exact()};
  copy.restore(env.snapshot());
  CHECK(copy.game_state().oxygen == -2);
  CHECK(copy.snapshot() == env.snapshot());
}

TEST_CASE(
    "every proper prefix of a MinAtar snapshot, one extra byte and a flipped byte are refused") {
  for (const char* id : kGames) {
    CAPTURE(id);
    EnvPtr env = played(id, 7, 200);
    const std::string before = env->snapshot();
    const std::string snap = played(id, 8, 200)->snapshot();
    size_t refused = 0;
    for (size_t n = 0; n < snap.size(); ++n) {
      try {
        env->restore(snap.substr(0, n));
      } catch (const RunError&) {
        ++refused;
      }
    }
    CHECK(refused == snap.size());
    CHECK_THROWS_WITH_AS(env->restore(snap + '\0'), doctest::Contains("truncated or padded"),
                         RunError);
    std::string flipped = snap;
    flipped[snap.size() / 3] ^= 1;
    CHECK_THROWS_WITH_AS(env->restore(flipped), doctest::Contains("checksum mismatch"), RunError);
    // Nothing of the refused bytes reached the env.
    CHECK(env->snapshot() == before);
  }
}

TEST_CASE("a MinAtar restore refuses another game's, another env's or other options' bytes") {
  EnvPtr seaquest = played("Seaquest-MinAtar", 21, 200);
  const std::string before = seaquest->snapshot();
  CHECK_THROWS_WITH_AS(seaquest->restore(played("Breakout-MinAtar", 21, 200)->snapshot()),
                       "Seaquest-MinAtar snapshot: field 'id': the checkpoint has "
                       "Breakout-MinAtar, this env has Seaquest-MinAtar",
                       RunError);
  CartPole cartpole;
  Obs four(4);
  cartpole.reset(0, four);
  CHECK_THROWS_WITH_AS(seaquest->restore(cartpole.snapshot()),
                       doctest::Contains("the checkpoint has CartPole-v1"), RunError);
  CHECK(seaquest->snapshot() == before);

  // The options a trajectory depends on must match.
  const std::string breakout = played("Breakout-MinAtar", 2, 100)->snapshot();
  const auto with = [](std::string kv) {
    return make("Breakout-MinAtar", EnvOptions::parse(std::vector<std::string>{kv}));
  };
  CHECK_THROWS_WITH_AS(with("sticky_action_prob=0")->restore(breakout),
                       doctest::Contains("field 'sticky_action_prob': the checkpoint has 0.1, "
                                         "this env has 0"),
                       RunError);
  CHECK_THROWS_WITH_AS(
      with("actions=full")->restore(breakout),
      doctest::Contains("field 'num_actions': the checkpoint has 3, this env has 6"), RunError);
  CHECK_THROWS_WITH_AS(with("difficulty_ramping=off")->restore(breakout),
                       doctest::Contains("field 'difficulty_ramping'"), RunError);
  CHECK_THROWS_WITH_AS(with("max_episode_steps=100")->restore(breakout),
                       doctest::Contains("field 'max_episode_steps'"), RunError);

  // An env never reset has no game state to store, and round-trips as such.
  EnvPtr fresh = make("Asterix-MinAtar"), copy = played("Asterix-MinAtar", 3, 50);
  copy->restore(fresh->snapshot());
  CHECK(copy->snapshot() == fresh->snapshot());
  CHECK_THROWS_AS(copy->step(0, four), std::logic_error);
}

TEST_CASE("a MinAtar restore refuses an out-of-range field and leaves the env as it was") {
  // The target is in another state than the snapshots, so a partial restore would show.
  Breakout target{exact()};
  Obs obs(400);
  target.reset(99, obs);
  for (int t = 0; t < 5; ++t) target.step(2, obs);
  const std::string before = target.snapshot();
  const auto refused = [&](Env& env, const std::string& bytes, const char* what) {
    const std::string kept = env.snapshot();
    CHECK_THROWS_WITH_AS(env.restore(bytes), what, RunError);
    CHECK(env.snapshot() == kept);
  };

  // The game's fields pass set_game_state's checks; flags and grid cells are 0 or 1.
  Breakout a{exact()};
  a.reset(4, obs);
  const std::string snap = a.snapshot();
  refused(target, with_field(snap, "game/paddle", 10),
          "Breakout-MinAtar snapshot: field 'game': Breakout-MinAtar: state field paddle = 10 is "
          "outside [0, 9]");
  refused(target, with_field(snap, "game/strike", uint8_t(2)),
          "Breakout-MinAtar snapshot: field 'game/strike': a bool byte is 2; expected 0 or 1");
  refused(target, with_field(snap, "game/bricks", uint8_t(2), 15),
          "Breakout-MinAtar snapshot: field 'game/bricks': cell 15 is 2; expected 0 or 1");

  // The base: the last executed action (Breakout's are full actions 0, 1 and 3), the step count
  // and the stream.
  refused(target, with_field(snap, "last_action", 4),
          "Breakout-MinAtar snapshot: field 'last_action': full action 4 is not in this env's "
          "action set");
  refused(target, with_field(snap, "t", -3),
          "Breakout-MinAtar snapshot: field 't': step count -3 is negative");
  std::string zero = snap;
  for (size_t i = 0; i < 4; ++i) zero = with_field(zero, "rng/s", uint64_t(0), i);
  refused(target, zero, "Breakout-MinAtar snapshot: field 'rng': the stream state is all zero");
  CHECK(target.snapshot() == before);

  // A Seaquest list longer than its capacity is refused before any entity is read.
  Seaquest sea{exact()}, sea_target{exact()};
  Obs big(1000);
  sea.reset(4, big);
  sea_target.reset(5, big);
  refused(sea_target, with_field(sea.snapshot(), "game/divers/size", 5),
          "Seaquest-MinAtar snapshot: field 'game/divers/size': 5 entities stored; this list "
          "holds 0 to 4");
}
