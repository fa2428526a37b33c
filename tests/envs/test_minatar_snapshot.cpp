// MinAtar snapshots (MinAtarEnv::snapshot / restore, envs/minatar/minatar_snapshot.hpp): for
// each of the five games with sticky actions on, a restored env continues the original's
// trajectory bit for bit, equal states give equal bytes of a fixed size, every state a random run
// reaches restores (ended episodes included), and bad bytes are refused with a message and no
// change to the env. A VectorEnv of a MinAtar game round-trips too.
#include <doctest/doctest.h>

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "envs/classic/cartpole.hpp"
#include "envs/minatar/breakout.hpp"
#include "envs/minatar/seaquest.hpp"
#include "envs/registry.hpp"
#include "envs/vector_env.hpp"
#include "tensor/rng.hpp"

namespace {

using orthorl::Rng;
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
using orthorl::envs::VectorEnv;
using Obs = std::vector<float>;

// Every game with its snapshot size: a header of 26 bytes plus the id, 58 bytes of stream, last
// action, step count and flags, then the game's state.
struct Game {
  const char* id;
  size_t snapshot_bytes;
};
const Game kGames[] = {{"Breakout-MinAtar", 225},
                       {"SpaceInvaders-MinAtar", 433},
                       {"Freeway-MinAtar", 239},
                       {"Asterix-MinAtar", 187},
                       {"Seaquest-MinAtar", 4650}};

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

// The index of the first byte where two equally long snapshots differ.
size_t first_difference(const std::string& a, const std::string& b) {
  REQUIRE(a.size() == b.size());
  size_t i = 0;
  while (i < a.size() && a[i] == b[i]) ++i;
  REQUIRE(i < a.size());
  return i;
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
  for (const Game& g : kGames) {
    CAPTURE(g.id);
    EnvPtr env = played(g.id, 11, 400);
    const std::string snap = env->snapshot();
    const std::string picture = env->render();
    const std::vector<int> actions = random_actions(*env, 1000, 12);
    const Trace original = play(*env, actions);
    episodes += original.episodes;

    // Into a fresh env of the same id: the same state, then the same steps.
    EnvPtr fresh = make(g.id);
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

TEST_CASE("MinAtar snapshots of equally played envs are equal bytes of one size per game") {
  for (const Game& g : kGames) {
    CAPTURE(g.id);
    const std::string a = played(g.id, 5, 300)->snapshot();
    CHECK(played(g.id, 5, 300)->snapshot() == a);
    CHECK(a.size() == g.snapshot_bytes);
    const std::string other = played(g.id, 6, 300)->snapshot();
    CHECK(other.size() == g.snapshot_bytes);
    CHECK(other != a);
  }
}

TEST_CASE("every state of a long random MinAtar run restores, ended episodes included") {
  for (const Game& g : kGames) {
    CAPTURE(g.id);
    EnvPtr env = make(g.id), copy = make(g.id);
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

TEST_CASE("every proper prefix of a MinAtar snapshot, and one extra byte, is refused") {
  for (const Game& g : kGames) {
    CAPTURE(g.id);
    EnvPtr env = played(g.id, 7, 200);
    const std::string before = env->snapshot();
    const std::string snap = played(g.id, 8, 200)->snapshot();
    size_t refused = 0;
    for (size_t n = 0; n < snap.size(); ++n) {
      try {
        env->restore(snap.substr(0, n));
      } catch (const std::invalid_argument&) {
        ++refused;
      }
    }
    CHECK(refused == snap.size());
    const auto size_message = [&](size_t n) {
      return std::string(g.id) + ": cannot restore the snapshot: it has " + std::to_string(n) +
             " bytes, expected " + std::to_string(snap.size());
    };
    const std::string short_by_one = size_message(snap.size() - 1);
    const std::string long_by_one = size_message(snap.size() + 1);
    CHECK_THROWS_WITH_AS(env->restore(snap.substr(0, snap.size() - 1)), short_by_one.c_str(),
                         std::invalid_argument);
    CHECK_THROWS_WITH_AS(env->restore(snap + '\0'), long_by_one.c_str(), std::invalid_argument);
    CHECK_THROWS_WITH_AS(env->restore(snap.substr(0, 12)),
                         doctest::Contains("snapshot is truncated"), std::invalid_argument);
    // Nothing of the refused bytes reached the env.
    CHECK(env->snapshot() == before);
  }
}

TEST_CASE("a MinAtar restore refuses another game's, another env's or other options' bytes") {
  EnvPtr seaquest = played("Seaquest-MinAtar", 21, 200);
  const std::string before = seaquest->snapshot();
  CHECK_THROWS_WITH_AS(
      seaquest->restore(played("Breakout-MinAtar", 21, 200)->snapshot()),
      "Seaquest-MinAtar: cannot restore the snapshot: it is a snapshot of Breakout-MinAtar",
      std::invalid_argument);
  CartPole cartpole;
  Obs four(4);
  cartpole.reset(0, four);
  CHECK_THROWS_WITH_AS(seaquest->restore(cartpole.snapshot()),
                       doctest::Contains("it is not a MinAtar snapshot"), std::invalid_argument);
  CHECK(seaquest->snapshot() == before);

  // The options a trajectory depends on must match.
  const std::string breakout = played("Breakout-MinAtar", 2, 100)->snapshot();
  const std::vector<std::string> no_sticky = {"sticky_action_prob=0"}, full = {"actions=full"};
  CHECK_THROWS_WITH_AS(make("Breakout-MinAtar", EnvOptions::parse(no_sticky))->restore(breakout),
                       doctest::Contains("sticky_action_prob 0.100000, this env has 0.000000"),
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(make("Breakout-MinAtar", EnvOptions::parse(full))->restore(breakout),
                       doctest::Contains("taken with 3 actions, this env has 6"),
                       std::invalid_argument);

  // A snapshot needs a started episode.
  CHECK_THROWS_WITH_AS(make("Asterix-MinAtar")->snapshot(),
                       "Asterix-MinAtar: snapshot() before reset()", std::logic_error);
}

TEST_CASE("a MinAtar restore refuses an out-of-range field and leaves the env as it was") {
  // The target is in another state than the snapshots, so a partial restore would show.
  Breakout target{exact()};
  Obs obs(400);
  target.reset(99, obs);
  for (int t = 0; t < 5; ++t) target.step(2, obs);
  const std::string before = target.snapshot();

  // Two snapshots that differ in one field locate that field's bytes.
  Breakout a{exact()};
  a.reset(4, obs);
  const BreakoutState s = a.game_state();
  const std::string snap = a.snapshot();
  BreakoutState moved = s;
  moved.paddle = 3;
  a.set_game_state(moved);
  std::string bad = snap;
  bad[first_difference(snap, a.snapshot())] = 10;
  CHECK_THROWS_WITH_AS(target.restore(bad),
                       "Breakout-MinAtar: state field paddle = 10 is outside [0, 9]",
                       std::invalid_argument);
  BreakoutState struck = s;
  struck.strike = true;
  a.set_game_state(struck);
  bad = snap;
  const size_t strike = first_difference(snap, a.snapshot());
  bad[strike] = 2;
  const std::string not_a_bool = "Breakout-MinAtar: snapshot byte " + std::to_string(strike) +
                                 " is 2 where a bool (0 or 1) is expected";
  CHECK_THROWS_WITH_AS(target.restore(bad), not_a_bool.c_str(), std::invalid_argument);

  // The last executed action: Breakout's actions are noop, left and right (full 0, 1, 3).
  Breakout noop{exact()}, right{exact()};
  noop.reset(4, obs);
  right.reset(4, obs);
  noop.step(0, obs);
  right.step(2, obs);
  bad = noop.snapshot();
  bad[first_difference(bad, right.snapshot())] = 4;
  CHECK_THROWS_WITH_AS(target.restore(bad),
                       "Breakout-MinAtar: cannot restore the snapshot: its last action 4 is not "
                       "in this env's action set",
                       std::invalid_argument);
  CHECK(target.snapshot() == before);

  // A Seaquest list longer than its capacity.
  Seaquest sea{exact()}, sea_target{exact()};
  Obs big(1000);
  sea.reset(4, big);
  sea_target.reset(5, big);
  const std::string sea_before = sea_target.snapshot();
  const std::string sea_snap = sea.snapshot();
  SeaquestState one_diver = sea.game_state();
  one_diver.divers.push(SeaquestEntity{0, 3, true, 5, 0});
  sea.set_game_state(one_diver);
  bad = sea_snap;
  bad[first_difference(sea_snap, sea.snapshot())] = 5;
  CHECK_THROWS_WITH_AS(sea_target.restore(bad),
                       "Seaquest-MinAtar: state field divers count = 5 is outside [0, 4]",
                       std::invalid_argument);
  CHECK(sea_target.snapshot() == sea_before);
}

TEST_CASE("a VectorEnv of a MinAtar game continues bit for bit after its restore") {
  for (const Game& g : kGames) {
    CAPTURE(g.id);
    const auto factory = [&g] { return make(g.id); };
    VectorEnv v(4, factory, 1);
    v.reset(8);
    Rng rng(8, Rng::kStreamAgent);
    const int n = v.action_space().n;
    const auto random_step = [&](VectorEnv& e) {
      std::vector<int> a(4);
      for (int& x : a) x = int(rng.integer(uint64_t(n)));
      e.step(a);
    };
    for (int t = 0; t < 300; ++t) random_step(v);
    const std::string snap = v.snapshot();

    // 300 steps of every output, from the same action stream each time.
    const auto record = [&](VectorEnv& e) {
      rng = Rng(9, Rng::kStreamAgent);
      std::string out;
      for (int t = 0; t < 300; ++t) {
        random_step(e);
        add(out, e.obs().data(), e.obs().size());
        add(out, e.final_obs().data(), e.final_obs().size());
        add(out, e.rewards().data(), e.rewards().size());
        add(out, e.terminated().data(), e.terminated().size());
        add(out, e.truncated().data(), e.truncated().size());
        add(out, e.episode_return().data(), e.episode_return().size());
        add(out, e.episode_length().data(), e.episode_length().size());
      }
      return out;
    };
    const std::string original = record(v);
    VectorEnv w(4, factory, 1);
    w.restore(snap);
    CHECK(w.snapshot() == snap);
    CHECK(record(w) == original);
    v.restore(snap);
    CHECK(record(v) == original);
  }
}

TEST_CASE("a VectorEnv restore that fails part-way leaves every copy as it was") {
  const auto factory = [] { return make("Breakout-MinAtar"); };
  VectorEnv v(3, factory, 1);
  v.reset(4);
  const std::string good = v.snapshot();
  v.step(std::vector<int>{1, 2, 0});
  const std::string after_step = v.snapshot();
  // Cut in the observation buffers that follow the copies' records (about 700 of the snapshot's
  // 10k bytes): every copy restores, then the buffers are refused, and the copies roll back.
  const std::string cut = good.substr(0, good.size() * 3 / 4);
  CHECK_THROWS_AS(v.restore(cut), std::invalid_argument);
  CHECK(v.snapshot() == after_step);
}
