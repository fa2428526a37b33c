// Asterix-MinAtar: the rules on crafted situations (MinAtar v1.0.15 as REFERENCES.md 4.4
// describes it), the random draws and their order, ramping, determinism, the spaces, sticky
// actions, both action sets, and the uniform-random policy's statistics against the reference
// implementation's.
#include <doctest/doctest.h>

#include "minatar_play.hpp"
#include "minatar_reference.hpp"
#include "sticky_actions.hpp"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <vector>

#include "envs/checker.hpp"
#include "envs/minatar/asterix.hpp"
#include "envs/minatar/games.hpp"

namespace {

using orthorl::Rng;
using orthorl::envs::Asterix;
using orthorl::envs::AsterixEntity;
using orthorl::envs::AsterixState;
using orthorl::envs::MinAtarOptions;
using Obs = std::vector<float>;

constexpr int kPlayer = 0, kEnemy = 1, kTrail = 2, kGold = 3;
constexpr int kNoop = 0, kLeft = 1, kUp = 2, kRight = 3, kDown = 4, kFire = 5;

float at(const Obs& obs, int y, int x, int c) { return obs[(y * 10 + x) * 4 + c]; }

int count(const Obs& obs, int c) {
  int n = 0;
  for (int y = 0; y < 10; ++y)
    for (int x = 0; x < 10; ++x) n += at(obs, y, x, c) > 0.5f;
  return n;
}

int alive(const AsterixState& s) {
  int n = 0;
  for (const AsterixEntity& e : s.entities) n += e.alive;
  return n;
}

// No sticky actions and the full action set, so that an action is executed as given.
MinAtarOptions exact() {
  MinAtarOptions o;
  o.sticky_action_prob = 0;
  o.minimal_action_set = false;
  return o;
}

// The reset state with the player at (x, y) and timers that do nothing on the next step.
AsterixState calm(int x = 5, int y = 5) {
  AsterixState s;
  s.player_x = x;
  s.player_y = y;
  s.spawn_timer = 5;
  s.move_timer = 3;
  return s;
}

// A fresh env in the given state, ready to step.
struct Crafted {
  Asterix env;
  Obs obs = Obs(400);
  explicit Crafted(const AsterixState& s, const MinAtarOptions& o = exact()) : env(o) {
    env.reset(1, obs);
    env.set_game_state(s);
  }
  orthorl::envs::StepResult step(int full_action) { return env.step(full_action, obs); }
};

}  // namespace

TEST_CASE("Asterix reset puts the player at (5, 5) with no entities and full timers") {
  Asterix env{MinAtarOptions{}};
  Obs obs(400);
  env.reset(3, obs);
  const AsterixState& s = env.game_state();
  CHECK(s.player_x == 5);
  CHECK(s.player_y == 5);
  CHECK(alive(s) == 0);
  CHECK(s.spawn_speed == 10);
  CHECK(s.spawn_timer == 10);
  CHECK(s.move_speed == 5);
  CHECK(s.move_timer == 5);
  CHECK(s.ramp_timer == 100);
  CHECK(s.ramp_index == 0);
  CHECK(at(obs, 5, 5, kPlayer) == 1);
  CHECK(count(obs, kPlayer) == 1);
  CHECK(count(obs, kEnemy) + count(obs, kGold) + count(obs, kTrail) == 0);
}

TEST_CASE("the Asterix player moves within columns 0 to 9 and rows 1 to 8; fire does nothing") {
  Crafted c(calm(0, 1));
  c.step(kLeft);
  c.step(kUp);
  CHECK(c.env.game_state().player_x == 0);
  CHECK(c.env.game_state().player_y == 1);
  c.env.set_game_state(calm(9, 8));
  c.step(kRight);
  c.step(kDown);
  CHECK(c.env.game_state().player_x == 9);
  CHECK(c.env.game_state().player_y == 8);
  c.env.set_game_state(calm(4, 4));
  c.step(kFire);
  CHECK(c.env.game_state().player_x == 4);
  CHECK(c.env.game_state().player_y == 4);
  c.step(kRight);
  c.step(kUp);
  CHECK(c.env.game_state().player_x == 5);
  CHECK(c.env.game_state().player_y == 3);
}

TEST_CASE("touching Asterix gold scores once and removes it; touching an enemy ends the episode") {
  SUBCASE("the player steps onto gold") {
    AsterixState s = calm(5, 4);
    s.entities[2] = AsterixEntity{true, 5, false, true};  // row 3
    Crafted c(s);
    const auto r = c.step(kUp);
    CHECK(r.reward == 1);
    CHECK_FALSE(r.terminated);
    CHECK(alive(c.env.game_state()) == 0);
    CHECK(count(c.obs, kGold) == 0);
    CHECK(c.step(kNoop).reward == 0);
  }
  SUBCASE("gold moves onto the player") {
    AsterixState s = calm(5, 3);
    s.move_timer = 0;
    s.entities[2] = AsterixEntity{true, 4, true, true};
    Crafted c(s);
    CHECK(c.step(kNoop).reward == 1);
    CHECK(c.env.game_state().move_timer == 4);  // restarted at move_speed 5, counted down
  }
  SUBCASE("the player steps onto an enemy") {
    AsterixState s = calm(5, 5);
    s.entities[4] = AsterixEntity{true, 4, false, false};  // row 5
    Crafted c(s);
    const auto r = c.step(kLeft);
    CHECK(r.terminated);
    CHECK(r.reward == 0);
    CHECK(at(c.obs, 5, 4, kPlayer) == 1);
    CHECK(at(c.obs, 5, 4, kEnemy) == 1);
    CHECK_THROWS_AS(c.step(kNoop), std::logic_error);
  }
  SUBCASE("an enemy moves onto the player") {
    AsterixState s = calm(5, 5);
    s.move_timer = 0;
    s.entities[4] = AsterixEntity{true, 6, false, false};
    Crafted c(s);
    CHECK(c.step(kNoop).terminated);
  }
  SUBCASE("an entity in another row passes by") {
    AsterixState s = calm(5, 5);
    s.move_timer = 0;
    s.entities[3] = AsterixEntity{true, 6, false, false};  // row 4
    Crafted c(s);
    CHECK_FALSE(c.step(kNoop).terminated);
    CHECK(c.env.game_state().entities[3].x == 5);
  }
}

TEST_CASE("Asterix entities step every move_speed steps, leave past the edge and trail behind") {
  AsterixState s = calm(5, 8);
  s.move_timer = 0;
  s.entities[0] = AsterixEntity{true, 9, true, false};   // right-mover leaving
  s.entities[1] = AsterixEntity{true, 0, true, true};    // right-mover at the left edge
  s.entities[5] = AsterixEntity{true, 3, false, false};  // left-mover
  Crafted c(s);
  c.step(kNoop);
  const AsterixState& t = c.env.game_state();
  CHECK_FALSE(t.entities[0].alive);
  CHECK(t.entities[1].x == 1);
  CHECK(t.entities[5].x == 2);
  CHECK(at(c.obs, 2, 1, kGold) == 1);
  CHECK(at(c.obs, 2, 0, kTrail) == 1);
  CHECK(at(c.obs, 6, 2, kEnemy) == 1);
  CHECK(at(c.obs, 6, 3, kTrail) == 1);
  CHECK(count(c.obs, kTrail) == 2);
  // Next move after move_speed = 5 steps.
  std::vector<int> xs;
  for (int k = 0; k < 10; ++k) {
    c.step(kNoop);
    xs.push_back(c.env.game_state().entities[1].x);
  }
  CHECK(xs == std::vector<int>{1, 1, 1, 1, 2, 2, 2, 2, 2, 3});
  // A trail off the grid is not drawn: a left-mover spawned at x = 9 has none until it moves.
  AsterixState u = calm();
  u.entities[7] = AsterixEntity{true, 9, false, false};
  u.entities[6] = AsterixEntity{true, 0, true, false};
  Crafted d(u);
  d.step(kNoop);
  CHECK(count(d.obs, kTrail) == 0);
}

TEST_CASE("Asterix spawns on the eleventh step at an edge, then every spawn_speed steps") {
  Crafted c(AsterixState{});
  std::vector<int> counts;
  for (int t = 1; t <= 21; ++t) {
    c.step(kNoop);
    const AsterixState& s = c.env.game_state();
    counts.push_back(alive(s));
    // Clear the board after each spawn so that nothing reaches the player.
    if (t == 11) {
      for (int i = 0; i < 8; ++i) {
        const AsterixEntity& e = s.entities[i];
        if (!e.alive) continue;
        // Spawned at x = 0 or 9, already moved once (the move timer also ran out on step 11).
        CHECK(e.x == (e.lr ? 1 : 8));
      }
    }
    AsterixState cleared = s;
    cleared.entities = {};
    c.env.set_game_state(cleared);
  }
  std::vector<int> expected(21, 0);
  expected[10] = expected[20] = 1;
  CHECK(counts == expected);
}

TEST_CASE("Asterix spawns draw side, kind, then a free slot, and draw side and kind when full") {
  // After reset(seed) the env's stream is Rng(seed): reset draws nothing, each step first draws
  // the sticky uniform (documented in minatar_env.hpp).
  for (uint64_t seed = 0; seed < 30; ++seed) {
    Asterix env{exact()};
    Obs obs(400);
    env.reset(seed, obs);
    Rng replica(seed);
    // Step 1: every slot taken (none on the player), spawn due: two uniforms, no slot.
    AsterixState full = calm(5, 1);
    full.spawn_timer = 0;
    for (AsterixEntity& e : full.entities) e = AsterixEntity{true, 5, true, true};
    full.entities[0].x = 9;
    env.set_game_state(full);
    env.step(kNoop, obs);
    CHECK(alive(env.game_state()) == 8);
    for (int k = 0; k < 3; ++k) replica.uniform();
    // Step 2: only slots 2 and 6 free: two uniforms, then one of the two free slots.
    AsterixState two = calm(5, 5);
    two.spawn_timer = 0;
    for (AsterixEntity& e : two.entities) e = AsterixEntity{true, 9, false, true};
    two.entities[2] = two.entities[6] = AsterixEntity{};
    env.set_game_state(two);
    env.step(kNoop, obs);
    replica.uniform();
    const bool lr = replica.uniform() < 0.5;
    const bool gold = replica.uniform() < 1.0 / 3.0;
    const int slot = replica.integer(2) == 0 ? 2 : 6;
    const AsterixEntity& e = env.game_state().entities[slot];
    REQUIRE(e.alive);
    CHECK(e.lr == lr);
    CHECK(e.gold == gold);
    CHECK(e.x == (lr ? 0 : 9));
    CHECK_FALSE(env.game_state().entities[slot == 2 ? 6 : 2].alive);
  }
}

TEST_CASE("Asterix ramping speeds up spawns every ramp and moves every other ramp, then stops") {
  SUBCASE("the first two ramps come after 102 and 204 steps") {
    Crafted c(AsterixState{});
    for (int t = 1; t <= 204; ++t) {
      c.step(kNoop);
      AsterixState s = c.env.game_state();
      if (t == 101) CHECK(s.ramp_timer == -1);
      if (t == 101) CHECK(s.spawn_speed == 10);
      if (t == 102) CHECK(s.spawn_speed == 9);
      if (t == 102) CHECK(s.move_speed == 5);
      if (t == 102) CHECK(s.ramp_index == 1);
      if (t == 203) CHECK(s.spawn_speed == 9);
      s.entities = {};
      c.env.set_game_state(s);
    }
    CHECK(c.env.game_state().spawn_speed == 8);
    CHECK(c.env.game_state().move_speed == 4);
    CHECK(c.env.game_state().ramp_index == 2);
    CHECK(c.env.game_state().ramp_timer == 100);
  }
  SUBCASE("an odd ramp also lowers move_speed; ramping ends at 1 and 1") {
    AsterixState s = calm();
    s.spawn_speed = 2;
    s.move_speed = 2;
    s.ramp_timer = -1;
    s.ramp_index = 7;
    Crafted c(s);
    c.step(kNoop);
    CHECK(c.env.game_state().spawn_speed == 1);
    CHECK(c.env.game_state().move_speed == 1);
    CHECK(c.env.game_state().ramp_index == 8);
    AsterixState t = c.env.game_state();
    t.ramp_timer = -1;
    c.env.set_game_state(t);
    c.step(kNoop);
    CHECK(c.env.game_state().ramp_index == 8);
    CHECK(c.env.game_state().ramp_timer == -1);
  }
  SUBCASE("without ramping nothing changes") {
    AsterixState s = calm();
    s.ramp_timer = -1;
    MinAtarOptions o = exact();
    o.difficulty_ramping = false;
    Crafted c(s, o);
    c.step(kNoop);
    CHECK(c.env.game_state().spawn_speed == 10);
    CHECK(c.env.game_state().ramp_index == 0);
    CHECK(c.env.game_state().ramp_timer == -1);
  }
}

TEST_CASE("Asterix's crafted states are checked field by field") {
  Crafted c(calm());
  CHECK_THROWS_AS(c.env.set_game_state(calm(5, 0)), std::invalid_argument);
  CHECK_THROWS_AS(c.env.set_game_state(calm(10, 5)), std::invalid_argument);
  AsterixState s = calm();
  s.entities[3].x = -1;
  CHECK_THROWS_AS(c.env.set_game_state(s), std::invalid_argument);
  s = calm();
  s.spawn_speed = 0;
  CHECK_THROWS_AS(c.env.set_game_state(s), std::invalid_argument);
}

TEST_CASE("Asterix offers the minimal set n, l, u, r, d and the full six-action set") {
  Asterix minimal{MinAtarOptions{}};
  CHECK(minimal.action_space().n == 5);
  CHECK(minimal.action_map() == std::vector<int>{0, 1, 2, 3, 4});
  CHECK(minimal.observation_space().shape == std::vector<int>{10, 10, 4});
  MinAtarOptions o;
  o.minimal_action_set = false;
  Asterix full{o};
  CHECK(full.action_space().n == 6);
  Obs obs(400);
  minimal.reset(1, obs);
  CHECK_THROWS_AS(minimal.step(5, obs), std::invalid_argument);
  full.reset(1, obs);
  CHECK_NOTHROW(full.step(5, obs));
}

TEST_CASE("Asterix passes the env checker with the full action set") {
  orthorl::test::check_full_action_set<Asterix>();
}

TEST_CASE("Asterix observations stay inside the space over thousands of random steps") {
  for (bool minimal : {true, false}) {
    const auto play = orthorl::test::random_play<Asterix>(
        minimal, 20000, [](const Asterix& env, const Obs& obs, const orthorl::envs::StepResult& r) {
          REQUIRE(count(obs, kPlayer) == 1);
          REQUIRE(count(obs, kEnemy) + count(obs, kGold) == alive(env.game_state()));
          REQUIRE(r.reward <= 1);
        });
    CHECK(play.episodes > 100);
  }
}

TEST_CASE("Asterix's sticky actions repeat the last executed action, also across reset") {
  MinAtarOptions o;
  o.sticky_action_prob = 0.5;
  Asterix env{o};
  Obs obs(400);
  env.reset(9, obs);
  // The player's move from (5, 5) tells the executed action, coded as dx + 10 dy.
  auto executed = [&](int agent_action) {
    env.set_game_state(calm(5, 5));
    env.step(agent_action, obs);
    return (env.game_state().player_x - 5) + 10 * (env.game_state().player_y - 5);
  };
  constexpr int kMove[5] = {0, -1, -10, +1, +10};  // minimal actions n, l, u, r, d
  // After executing down, reset, then ask for up: down is repeated, never a no-op.
  orthorl::test::check_sticky_statistics(
      kMove, executed, [&] { env.reset(std::nullopt, obs); }, 4, 2);
}

TEST_CASE(
    "Asterix's random-policy return and length agree with MinAtar's within sampling error, "
    "both action sets") {
  // Sticky 0.1, ramping on; the minimal set n, l, u, r, d and the full six.
  for (const char* set : {"minimal", "full"})
    orthorl::test::check_random_policy_against_minatar("Asterix-MinAtar", set);
}
