// Seaquest-MinAtar: the rules on crafted situations (MinAtar v1.0.15 as REFERENCES.md 4.6
// describes it, quirks included), the spawn draws replayed from the env's stream, the env
// checker, determinism, the spaces, sticky actions, both action sets, and the uniform-random
// policy's statistics against the reference implementation's.
#include <doctest/doctest.h>

#include "minatar_play.hpp"
#include "minatar_reference.hpp"
#include "sticky_actions.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include "envs/checker.hpp"
#include "envs/minatar/games.hpp"
#include "envs/minatar/seaquest.hpp"

namespace {

using orthorl::Rng;
using orthorl::envs::MinAtarOptions;
using orthorl::envs::Seaquest;
using orthorl::envs::SeaquestEntity;
using orthorl::envs::SeaquestState;
using orthorl::envs::StepResult;
using Obs = std::vector<float>;

constexpr int kChannels = 10;
constexpr int kFront = 0, kBack = 1, kFriendly = 2, kTrail = 3, kEnemyBullet = 4, kFish = 5,
              kSub = 6, kOxygen = 7, kDiverGauge = 8, kDiver = 9;
constexpr int kNoop = 0, kLeft = 1, kUp = 2, kRight = 3, kDown = 4, kFire = 5;

float at(const Obs& obs, int y, int x, int c) { return obs[(y * 10 + x) * kChannels + c]; }

int count(const Obs& obs, int c) {
  int n = 0;
  for (int y = 0; y < 10; ++y)
    for (int x = 0; x < 10; ++x) n += at(obs, y, x, c) > 0.5f;
  return n;
}

// Cells of row 9 lit on channel c, as a string of 0/1.
std::string gauge(const Obs& obs, int c) {
  std::string g;
  for (int x = 0; x < 10; ++x) g += at(obs, 9, x, c) > 0.5f ? '1' : '0';
  return g;
}

// No sticky actions and the full action set, so that an action is executed as given.
MinAtarOptions exact(bool ramping = true) {
  MinAtarOptions o;
  o.sticky_action_prob = 0;
  o.minimal_action_set = false;
  o.difficulty_ramping = ramping;
  return o;
}

// A calm sea: the sub under water at (4, 4) facing left with one diver aboard, no entities, and
// no spawn due for a while.
SeaquestState calm() {
  SeaquestState s;
  s.sub_x = 4;
  s.sub_y = 4;
  s.sub_right = false;
  s.diver_count = 1;
  s.surface = false;
  s.enemy_spawn_timer = 20;
  s.diver_spawn_timer = 30;
  return s;
}

SeaquestEntity entity(int x, int y, bool right, int move_timer = 5, int shot_timer = 10) {
  return {x, y, right, move_timer, shot_timer};
}

// A fresh env in the given state, ready to step.
struct Crafted {
  Seaquest env;
  Obs obs = Obs(1000);
  explicit Crafted(const SeaquestState& s, const MinAtarOptions& o = exact(), uint64_t seed = 1)
      : env(o) {
    env.reset(seed, obs);
    env.set_game_state(s);
  }
  StepResult step(int full_action) { return env.step(full_action, obs); }
  const SeaquestState& state() const { return env.game_state(); }
};

// The spawn draws MinAtar makes, replayed from a copy of the env's stream after its sticky draw.
struct SpawnDraws {
  bool enemy_right, is_sub, diver_right;
  int enemy_y, diver_y;
};
SpawnDraws replay_spawns(uint64_t seed) {
  Rng r(seed);
  r.uniform();  // the sticky draw comes first on every step
  SpawnDraws d{};
  d.enemy_right = r.uniform() < 0.5;
  d.is_sub = r.uniform() < 1.0 / 3.0;
  d.enemy_y = 1 + int(r.integer(8));
  d.diver_right = r.uniform() < 0.5;
  d.diver_y = 1 + int(r.integer(8));
  return d;
}

}  // namespace

TEST_CASE("Seaquest reset puts the sub at the surface in column 5 facing left with a full tank") {
  Seaquest env{MinAtarOptions{}};
  Obs obs(1000);
  env.reset(3, obs);
  CHECK(env.observation_space().shape == std::vector<int>{10, 10, 10});
  CHECK(count(obs, kFront) == 1);
  CHECK(at(obs, 0, 5, kFront) == 1);
  CHECK(count(obs, kBack) == 1);
  CHECK(at(obs, 0, 6, kBack) == 1);
  CHECK(gauge(obs, kOxygen) == "1111111111");
  CHECK(count(obs, kOxygen) == 10);
  for (int c : {kFriendly, kTrail, kEnemyBullet, kFish, kSub, kDiverGauge, kDiver})
    CHECK(count(obs, c) == 0);
  const SeaquestState& s = env.game_state();
  CHECK(s.enemy_spawn_timer == 20);
  CHECK(s.diver_spawn_timer == 30);
  CHECK(s.move_speed == 5);
  CHECK(s.surface);
}

TEST_CASE("the Seaquest sub moves within rows 0..8, turns with left and right, its back behind") {
  Crafted c(calm());
  c.step(kRight);
  CHECK(c.state().sub_x == 5);
  CHECK(c.state().sub_right);
  CHECK(at(c.obs, 4, 5, kFront) == 1);
  CHECK(at(c.obs, 4, 4, kBack) == 1);
  c.step(kLeft);
  CHECK(c.state().sub_x == 4);
  CHECK_FALSE(c.state().sub_right);
  CHECK(at(c.obs, 4, 5, kBack) == 1);
  for (int t = 0; t < 6; ++t) c.step(kDown);
  CHECK(c.state().sub_y == 8);
  // At the edge the sub stays.
  SeaquestState e = calm();
  e.sub_x = 9;
  e.sub_right = true;
  Crafted d(e);
  d.step(kRight);
  CHECK(d.state().sub_x == 9);
  CHECK(d.state().sub_right);
  CHECK(at(d.obs, 4, 8, kBack) == 1);
  Seaquest top{exact()};
  Obs obs(1000);
  top.reset(1, obs);
  top.step(kUp, obs);
  CHECK(top.game_state().sub_y == 0);
}

TEST_CASE("Seaquest spawns an enemy then a diver from draws made in MinAtar's order") {
  int subs = 0, fish = 0;
  for (uint64_t seed = 1; seed <= 40; ++seed) {
    SeaquestState s = calm();
    s.enemy_spawn_timer = 0;
    s.diver_spawn_timer = 0;
    Crafted c(s, exact(), seed);
    const SpawnDraws d = replay_spawns(seed);
    c.step(kNoop);
    const SeaquestState& after = c.state();
    // The newcomer sits on its edge; its timers already ticked once this step.
    REQUIRE(after.subs.size + after.fish.size == 1);
    const SeaquestEntity& e = d.is_sub ? after.subs[0] : after.fish[0];
    CHECK(after.subs.size == (d.is_sub ? 1 : 0));
    CHECK(e.x == (d.enemy_right ? 0 : 9));
    CHECK(e.y == d.enemy_y);
    CHECK(e.right == d.enemy_right);
    CHECK(e.move_timer == 4);
    if (d.is_sub) CHECK(e.shot_timer == 9);
    REQUIRE(after.divers.size == 1);
    CHECK(after.divers[0].x == (d.diver_right ? 0 : 9));
    CHECK(after.divers[0].y == d.diver_y);
    CHECK(after.divers[0].right == d.diver_right);
    CHECK(after.divers[0].move_timer == 4);
    CHECK(after.enemy_spawn_timer == 19);
    CHECK(after.diver_spawn_timer == 29);
    subs += d.is_sub;
    fish += !d.is_sub;
  }
  CHECK(subs > 3);
  CHECK(fish > 10);
}

TEST_CASE("a Seaquest spawn into a row with an enemy moving the other way is skipped, draws made") {
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    const SpawnDraws d = replay_spawns(seed);
    for (bool opposite : {true, false}) {
      SeaquestState s = calm();
      s.enemy_spawn_timer = 0;
      s.diver_spawn_timer = 0;
      s.fish.push(entity(2, d.enemy_y, opposite ? !d.enemy_right : d.enemy_right));
      Crafted c(s, exact(), seed);
      c.step(kNoop);
      const SeaquestState& after = c.state();
      CHECK(after.subs.size + after.fish.size == (opposite ? 1 : 2));
      // The diver comes from the fourth and fifth game draws either way.
      REQUIRE(after.divers.size == 1);
      CHECK(after.divers[0].y == d.diver_y);
      CHECK(after.divers[0].right == d.diver_right);
    }
  }
}

TEST_CASE("a Seaquest shot flies from the sub's cell and hits a fish before a sub in one cell") {
  SeaquestState s = calm();
  s.sub_right = true;
  s.fish.push(entity(6, 4, true));
  s.subs.push(entity(6, 4, true));
  Crafted c(s);
  c.step(kFire);
  REQUIRE(c.state().friendly_bullets.size == 1);
  CHECK(c.state().friendly_bullets[0].x == 5);
  CHECK(c.state().friendly_bullets[0].right);
  CHECK(at(c.obs, 4, 5, kFriendly) == 1);
  const StepResult r = c.step(kFire);  // on cool-down: no second shot
  CHECK(r.reward == 1);
  CHECK(c.state().fish.size == 0);
  CHECK(c.state().subs.size == 1);
  CHECK(c.state().friendly_bullets.size == 0);
  for (int t = 0; t < 3; ++t) c.step(kFire);
  CHECK(c.state().friendly_bullets.size == 0);
  c.step(kFire);  // five steps after the first shot
  CHECK(c.state().friendly_bullets.size == 1);
  // A shot leaving the grid is gone.
  SeaquestState edge = calm();
  edge.friendly_bullets.push(entity(0, 4, false, 0, 0));
  Crafted e(edge);
  e.step(kNoop);
  CHECK(e.state().friendly_bullets.size == 0);
}

TEST_CASE("a Seaquest enemy sub moving into a shot dies for +1 and still takes its shot") {
  SeaquestState s = calm();
  s.friendly_bullets.push(entity(7, 2, false, 0, 0));
  s.subs.push(entity(5, 2, true, 0, 0));
  Crafted c(s);
  const StepResult r = c.step(kNoop);
  CHECK(r.reward == 1);
  CHECK(c.state().subs.size == 0);
  CHECK(c.state().friendly_bullets.size == 0);
  // The dead sub's bullet, fired from (6, 2), has flown on to (7, 2).
  REQUIRE(c.state().enemy_bullets.size == 1);
  CHECK(c.state().enemy_bullets[0].x == 7);
  CHECK(c.state().enemy_bullets[0].y == 2);
  CHECK(c.state().enemy_bullets[0].right);
}

TEST_CASE("a Seaquest enemy sub shoots from its cell every 11 steps") {
  SeaquestState s = calm();
  s.subs.push(entity(2, 6, true, 5, 0));
  Crafted c(s);
  c.step(kNoop);
  REQUIRE(c.state().enemy_bullets.size == 1);
  CHECK(c.state().enemy_bullets[0].x == 3);
  CHECK(at(c.obs, 6, 3, kEnemyBullet) == 1);
  CHECK(at(c.obs, 6, 1, kTrail) == 1);  // the sub's trail
  for (int t = 0; t < 6; ++t) c.step(kNoop);
  CHECK(c.state().enemy_bullets[0].x == 9);
  c.step(kNoop);
  CHECK(c.state().enemy_bullets.size == 0);
  for (int t = 0; t < 3; ++t) c.step(kNoop);
  CHECK(c.state().enemy_bullets.size == 0);
  c.step(kNoop);  // the 12th step: 11 after the first shot
  REQUIRE(c.state().enemy_bullets.size == 1);
  CHECK(c.state().enemy_bullets[0].y == 6);
}

TEST_CASE("a fish, an enemy sub or an enemy bullet reaching the Seaquest sub ends the episode") {
  auto ends = [](SeaquestState s, int action) {
    Crafted c(s);
    const StepResult r = c.step(action);
    if (r.terminated) CHECK_THROWS_AS(c.step(kNoop), std::logic_error);
    return r.terminated;
  };
  SeaquestState s = calm();
  s.fish.push(entity(5, 4, false, 0));
  CHECK(ends(s, kNoop));
  s = calm();
  s.fish.push(entity(3, 4, false, 5));
  CHECK(ends(s, kLeft));  // the sub moving onto a fish
  s = calm();
  s.subs.push(entity(3, 4, true, 0));
  CHECK(ends(s, kNoop));
  s = calm();
  s.enemy_bullets.push(entity(5, 4, false, 0, 0));
  CHECK(ends(s, kNoop));
  s = calm();
  s.enemy_bullets.push(entity(5, 4, false, 0, 0));
  CHECK_FALSE(ends(s, kDown));  // stepping out of the bullet's row
  s = calm();
  s.fish.push(entity(5, 4, false, 1));
  CHECK_FALSE(ends(s, kNoop));  // not its move yet
}

TEST_CASE("Seaquest divers board the sub, at most six") {
  SeaquestState s = calm();
  s.divers.push(entity(3, 4, true, 0));
  Crafted c(s);
  c.step(kNoop);
  CHECK(c.state().divers.size == 0);
  CHECK(c.state().diver_count == 2);
  CHECK(gauge(c.obs, kDiverGauge) == "0000000110");
  // With six aboard a diver swims on through the sub.
  SeaquestState full = calm();
  full.diver_count = 6;
  full.divers.push(entity(5, 4, false, 0));
  Crafted d(full);
  d.step(kNoop);
  REQUIRE(d.state().divers.size == 1);
  CHECK(d.state().divers[0].x == 4);
  CHECK(d.state().diver_count == 6);
  CHECK(gauge(d.obs, kDiverGauge) == "0001111110");
  CHECK(at(d.obs, 4, 4, kDiver) == 1);
  CHECK(at(d.obs, 4, 5, kTrail) == 1);
  // A diver on the sub when there is room again is taken before it moves.
  SeaquestState on = calm();
  on.divers.push(entity(4, 4, false, 3));
  Crafted e(on);
  e.step(kNoop);
  CHECK(e.state().diver_count == 2);
}

TEST_CASE("Seaquest oxygen runs out: the episode ends on the step after it reaches 0") {
  SeaquestState s = calm();
  s.oxygen = 21;
  Crafted c(s);
  c.step(kNoop);
  CHECK(c.state().oxygen == 20);
  CHECK(gauge(c.obs, kOxygen) == "1000000000");
  c.step(kNoop);
  CHECK(gauge(c.obs, kOxygen) == "0000000000");
  SeaquestState low = calm();
  low.oxygen = 1;
  Crafted d(low);
  CHECK_FALSE(d.step(kNoop).terminated);
  CHECK(d.state().oxygen == 0);
  // MinAtar checks oxygen < 0 before this step's breath: at 0 the sub lives one more step,
  // and numpy reads the gauge's end -1 // 1 = -1 as "all but the last cell".
  CHECK_FALSE(d.step(kNoop).terminated);
  CHECK(d.state().oxygen == -1);
  CHECK(gauge(d.obs, kOxygen) == "1111111110");
  CHECK(d.step(kNoop).terminated);
}

TEST_CASE("Seaquest surfacing: none aboard ends the episode, some refill the tank and drop one") {
  SUBCASE("no diver") {
    SeaquestState s = calm();
    s.sub_y = 1;
    s.diver_count = 0;
    Crafted c(s);
    CHECK(c.step(kUp).terminated);
  }
  SUBCASE("three divers, twice, with ramping") {
    SeaquestState s = calm();
    s.sub_y = 1;
    s.diver_count = 3;
    s.oxygen = 50;
    Crafted c(s);
    StepResult r = c.step(kUp);
    CHECK_FALSE(r.terminated);
    CHECK(r.reward == 0);
    CHECK(c.state().oxygen == 200);
    CHECK(c.state().diver_count == 2);
    CHECK(c.state().surface);
    CHECK(c.state().enemy_spawn_speed == 19);
    CHECK(c.state().move_speed == 5);  // enemies speed up on odd ramp indices only
    CHECK(c.state().ramp_index == 1);
    // Staying at the surface costs nothing and is no new surfacing.
    for (int t = 0; t < 5; ++t) CHECK_FALSE(c.step(kNoop).terminated);
    CHECK(c.state().oxygen == 200);
    CHECK(c.state().diver_count == 2);
    c.step(kDown);
    CHECK(c.state().oxygen == 199);
    c.step(kUp);
    CHECK(c.state().diver_count == 1);
    CHECK(c.state().enemy_spawn_speed == 18);
    CHECK(c.state().move_speed == 4);
    CHECK(c.state().ramp_index == 2);
  }
  SUBCASE("six divers pay the oxygen bar and leave the count at -1") {
    SeaquestState s = calm();
    s.sub_y = 1;
    s.diver_count = 6;
    s.oxygen = 150;
    Crafted c(s);
    const StepResult r = c.step(kUp);
    CHECK(r.reward == 7);  // 150 * 10 // 200
    CHECK(c.state().diver_count == -1);
    CHECK(gauge(c.obs, kDiverGauge) == "0000000000");
    // At -1 an empty-handed surfacing is not the end; the count falls further.
    c.step(kDown);
    CHECK_FALSE(c.step(kUp).terminated);
    CHECK(c.state().diver_count == -2);
  }
  SUBCASE("without ramping, and at the fastest speeds, nothing speeds up") {
    SeaquestState s = calm();
    s.sub_y = 1;
    s.diver_count = 3;
    s.ramp_index = 1;
    Crafted c(s, exact(false));
    c.step(kUp);
    CHECK(c.state().enemy_spawn_speed == 20);
    CHECK(c.state().move_speed == 5);
    CHECK(c.state().ramp_index == 1);
    SeaquestState fast = s;
    fast.enemy_spawn_speed = 1;
    fast.move_speed = 2;
    Crafted d(fast);
    d.step(kUp);
    CHECK(d.state().enemy_spawn_speed == 1);
    CHECK(d.state().move_speed == 2);
    CHECK(d.state().ramp_index == 1);
  }
}

TEST_CASE("Seaquest draws a trail cell behind each fish, sub and diver when it is on the grid") {
  SeaquestState s = calm();
  s.fish.push(entity(3, 2, true));
  s.subs.push(entity(0, 6, true));
  s.divers.push(entity(9, 7, false));
  s.divers.push(entity(5, 8, false));
  Crafted c(s);
  c.step(kNoop);
  CHECK(at(c.obs, 2, 3, kFish) == 1);
  CHECK(at(c.obs, 2, 2, kTrail) == 1);
  CHECK(at(c.obs, 6, 0, kSub) == 1);
  CHECK(at(c.obs, 7, 9, kDiver) == 1);
  CHECK(at(c.obs, 8, 6, kTrail) == 1);
  CHECK(count(c.obs, kTrail) == 2);  // none off the grid
}

TEST_CASE("Seaquest crafted states are checked field by field") {
  Seaquest env{exact()};
  Obs obs(1000);
  env.reset(1, obs);
  SeaquestState s = calm();
  s.sub_y = 9;
  CHECK_THROWS_WITH_AS(env.set_game_state(s), doctest::Contains("sub_y = 9"),
                       std::invalid_argument);
  s = calm();
  s.sub_x = 0;
  s.sub_right = true;
  CHECK_THROWS_WITH_AS(env.set_game_state(s), doctest::Contains("facing right"),
                       std::invalid_argument);
  s = calm();
  s.fish.push(entity(10, 3, true));
  CHECK_THROWS_WITH_AS(env.set_game_state(s), doctest::Contains("fish[0].x = 10"),
                       std::invalid_argument);
  s = calm();
  s.oxygen = 201;
  CHECK_THROWS_AS(env.set_game_state(s), std::invalid_argument);
  s = calm();
  s.diver_count = 7;
  CHECK_THROWS_AS(env.set_game_state(s), std::invalid_argument);
  s = calm();
  s.divers.size = 5;
  CHECK_THROWS_WITH_AS(env.set_game_state(s), doctest::Contains("divers count"),
                       std::invalid_argument);
  SeaquestState full = calm();
  for (int i = 0; i < SeaquestState::kMaxDivers; ++i) full.divers.push(entity(0, 1, true));
  CHECK_THROWS_AS(full.divers.push(entity(0, 1, true)), std::logic_error);
}

TEST_CASE("Seaquest's minimal action set is the full six-action set") {
  MinAtarOptions minimal;
  MinAtarOptions full;
  full.minimal_action_set = false;
  const std::vector<int> all = {kNoop, kLeft, kUp, kRight, kDown, kFire};
  CHECK(Seaquest{minimal}.action_map() == all);
  CHECK(Seaquest{full}.action_map() == all);
  CHECK(Seaquest{minimal}.action_space().n == 6);
  CHECK(orthorl::envs::make_seaquest(minimal)->id() == "Seaquest-MinAtar");
}

TEST_CASE("Seaquest passes the env checker with the full action set, over 1000-step trajectories") {
  // Its seed checks compare 1000-step trajectories.
  orthorl::envs::CheckOptions opt;
  opt.trajectory_steps = 1000;
  orthorl::test::check_full_action_set<Seaquest>(opt);
}

TEST_CASE("Seaquest observations stay inside the space over thousands of random steps") {
  // Its minimal action set is the full one.
  const auto play = orthorl::test::random_play<Seaquest>(
      true, 30000, [](const Seaquest& env, const Obs& obs, const orthorl::envs::StepResult&) {
        const SeaquestState& s = env.game_state();
        REQUIRE(count(obs, kFront) == 1);
        REQUIRE(count(obs, kBack) == 1);
        REQUIRE(at(obs, s.sub_y, s.sub_x, kFront) == 1);
        // The gauges are a prefix (oxygen) and a suffix ending at column 8 (divers) of row 9.
        const std::string o = gauge(obs, kOxygen);
        REQUIRE(o.find("01") == std::string::npos);
        REQUIRE(at(obs, 9, 9, kDiverGauge) == 0);
      });
  CHECK(play.episodes > 100);
  CHECK(play.reward > 0);
}

TEST_CASE("Seaquest sticky actions repeat the last executed action, also across reset") {
  // With no spawn due the game draws nothing, so the env's stream holds only the sticky draws:
  // replay it and predict every executed action from the sub's move or a new shot.
  MinAtarOptions o;
  o.sticky_action_prob = 0.3;
  Seaquest env{o};
  Obs obs(1000);
  auto executed = [&](int agent_action) {
    env.set_game_state(calm());
    env.step(agent_action, obs);
    const SeaquestState& s = env.game_state();
    if (s.friendly_bullets.size == 1) return kFire;
    if (s.sub_x == 3) return kLeft;
    if (s.sub_x == 5) return kRight;
    if (s.sub_y == 3) return kUp;
    if (s.sub_y == 5) return kDown;
    return kNoop;
  };
  constexpr int kFullOf[6] = {0, 1, 2, 3, 4, 5};  // the minimal set is the full six
  orthorl::test::check_sticky_replay(0.3, kFullOf, 31, 6, kNoop, executed,
                                     [&](std::optional<uint64_t> seed) { env.reset(seed, obs); });
}

TEST_CASE(
    "Seaquest's random-policy return and length agree with MinAtar's within sampling error, "
    "both action sets") {
  // Sticky 0.1, ramping on; the minimal set is already all six actions.
  for (const char* set : {"minimal", "full"})
    orthorl::test::check_random_policy_against_minatar("Seaquest-MinAtar", set);
}
