// SpaceInvaders-MinAtar: the rules on crafted situations (MinAtar v1.0.15 as REFERENCES.md 4.5
// describes it), the env checker, determinism, the spaces, sticky actions (replayed draw by
// draw: the game itself draws nothing), both action sets, and the uniform-random policy's
// statistics against the reference implementation's.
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
#include "envs/minatar/space_invaders.hpp"

namespace {

using orthorl::Rng;
using orthorl::envs::MinAtarOptions;
using orthorl::envs::SpaceInvaders;
using orthorl::envs::SpaceInvadersState;
using orthorl::envs::StepResult;
using Obs = std::vector<float>;

constexpr int kChannels = 6;
constexpr int kCannon = 0, kAlien = 1, kAlienLeft = 2, kAlienRight = 3, kFriendly = 4, kEnemy = 5;
constexpr int kNoop = 0, kLeft = 1, kUp = 2, kRight = 3, kDown = 4, kFire = 5;  // full set

float at(const Obs& obs, int y, int x, int c) { return obs[(y * 10 + x) * kChannels + c]; }

int count(const Obs& obs, int c) {
  int n = 0;
  for (int y = 0; y < 10; ++y)
    for (int x = 0; x < 10; ++x) n += at(obs, y, x, c) > 0.5f;
  return n;
}

int count(const SpaceInvadersState::Map& m) {
  int n = 0;
  for (const auto& row : m)
    for (bool b : row) n += b;
  return n;
}

// No sticky actions and the full action set, so that an action is executed as given.
MinAtarOptions exact(bool ramping = true) {
  MinAtarOptions o;
  o.sticky_action_prob = 0;
  o.minimal_action_set = false;
  o.difficulty_ramping = ramping;
  return o;
}

// A quiet field: the cannon at `pos`, one alien parked at (0, 0), timers far from firing.
SpaceInvadersState quiet(int pos = 5) {
  SpaceInvadersState s;
  s.pos = pos;
  s.aliens[0][0] = true;
  s.alien_move_timer = 12;
  s.alien_shot_timer = 10;
  return s;
}

// A fresh env in the given state, ready to step.
struct Crafted {
  SpaceInvaders env;
  Obs obs = Obs(600);
  explicit Crafted(const SpaceInvadersState& s, const MinAtarOptions& o = exact()) : env(o) {
    env.reset(1, obs);
    env.set_game_state(s);
  }
  StepResult step(int full_action) { return env.step(full_action, obs); }
  const SpaceInvadersState& state() const { return env.game_state(); }
};

}  // namespace

TEST_CASE("SpaceInvaders reset puts the cannon at (9, 5) under a 4 x 6 wave moving left") {
  SpaceInvaders env{MinAtarOptions{}};
  Obs obs(600);
  env.reset(3, obs);
  CHECK(env.observation_space().shape == std::vector<int>{10, 10, 6});
  CHECK(count(obs, kCannon) == 1);
  CHECK(at(obs, 9, 5, kCannon) == 1);
  for (int y = 0; y < 10; ++y) {
    for (int x = 0; x < 10; ++x) {
      const float in_wave = (y <= 3 && x >= 2 && x <= 7) ? 1.0f : 0.0f;
      CHECK(at(obs, y, x, kAlien) == in_wave);
      CHECK(at(obs, y, x, kAlienLeft) == in_wave);
    }
  }
  CHECK(count(obs, kAlienRight) == 0);
  CHECK(count(obs, kFriendly) == 0);
  CHECK(count(obs, kEnemy) == 0);
  const SpaceInvadersState& s = env.game_state();
  CHECK(s.alien_move_timer == 12);
  CHECK(s.alien_shot_timer == 10);
  CHECK(s.shot_timer == 0);
}

TEST_CASE(
    "a SpaceInvaders shot rises a row per step, cools down five steps and leaves past row 0") {
  Crafted c(quiet(5));
  // The shot appears on row 8: placed on row 9, then moved in the same step.
  c.step(kFire);
  CHECK(c.state().friendly_bullets[8][5]);
  CHECK(count(c.state().friendly_bullets) == 1);
  CHECK(at(c.obs, 8, 5, kFriendly) == 1);
  // Four more fire presses are on cool-down and do nothing; the fifth after the shot fires.
  for (int t = 0; t < 4; ++t) c.step(kFire);
  CHECK(count(c.state().friendly_bullets) == 1);
  CHECK(c.state().friendly_bullets[4][5]);
  CHECK(c.state().pos == 5);
  c.step(kFire);
  CHECK(count(c.state().friendly_bullets) == 2);
  CHECK(c.state().friendly_bullets[3][5]);
  CHECK(c.state().friendly_bullets[8][5]);
  // The first shot reaches row 0 after nine steps and is gone on the tenth, not wrapped.
  for (int t = 0; t < 3; ++t) c.step(kNoop);
  CHECK(c.state().friendly_bullets[0][5]);
  c.step(kNoop);
  CHECK(count(c.state().friendly_bullets) == 1);
  CHECK(c.state().friendly_bullets[4][5]);
  CHECK_FALSE(c.state().friendly_bullets[9][5]);
}

TEST_CASE("a SpaceInvaders bullet meeting an alien scores +1 and removes both") {
  SpaceInvadersState s = quiet(5);
  s.aliens[5][5] = true;
  s.friendly_bullets[6][5] = true;
  Crafted c(s);
  const StepResult r = c.step(kNoop);
  CHECK(r.reward == 1);
  CHECK_FALSE(r.terminated);
  CHECK_FALSE(c.state().aliens[5][5]);
  CHECK(count(c.state().friendly_bullets) == 0);
  CHECK(count(c.state().aliens) == 1);  // the parked alien: no respawn yet
  // A bullet rising past an alien stepping down swaps cells with it: no hit, as in MinAtar.
  SpaceInvadersState p = quiet(5);
  p.aliens[0][0] = false;
  p.aliens[3][0] = true;
  p.alien_move_timer = 0;
  p.friendly_bullets[4][0] = true;
  Crafted d(p);
  CHECK(d.step(kNoop).reward == 0);
  CHECK(d.state().aliens[4][0]);
  CHECK(d.state().friendly_bullets[3][0]);
}

TEST_CASE("clearing a SpaceInvaders wave respawns it, one step faster per move down to 6") {
  auto clear_last = [](int interval, bool ramping) {
    SpaceInvadersState s;
    s.aliens[5][5] = true;
    s.friendly_bullets[6][5] = true;
    s.alien_dir = 1;
    s.move_interval = interval;
    Crafted c(s, exact(ramping));
    const StepResult r = c.step(kNoop);
    CHECK(r.reward == 1);
    return c.state();
  };
  const SpaceInvadersState a = clear_last(12, true);
  CHECK(count(a.aliens) == 24);
  for (int y = 0; y < 4; ++y)
    for (int x = 2; x < 8; ++x) CHECK(a.aliens[y][x]);
  CHECK(a.move_interval == 11);
  CHECK(a.ramp_index == 1);
  CHECK(a.alien_dir == 1);  // the direction is kept
  CHECK(clear_last(6, true).move_interval == 6);
  CHECK(clear_last(12, false).move_interval == 12);
  CHECK(clear_last(12, false).ramp_index == 0);
}

TEST_CASE(
    "the SpaceInvaders block moves sideways on its timer and turns and steps down at an edge") {
  // The full wave moves left once its timer runs out, then waits min(24, 12) = 12 steps. The
  // cannon sits in column 9, where the aliens' shots (from the column nearest it) cannot fall.
  SpaceInvaders env{exact()};
  Obs obs(600);
  env.reset(1, obs);
  SpaceInvadersState start = env.game_state();
  start.pos = 9;
  env.set_game_state(start);
  for (int t = 0; t < 12; ++t) env.step(kNoop, obs);
  CHECK(at(obs, 0, 2, kAlien) == 1);
  env.step(kNoop, obs);
  CHECK(at(obs, 0, 1, kAlien) == 1);
  CHECK(at(obs, 0, 7, kAlien) == 0);
  for (int t = 0; t < 11; ++t) env.step(kNoop, obs);
  CHECK(at(obs, 0, 1, kAlien) == 1);
  env.step(kNoop, obs);
  CHECK(at(obs, 0, 0, kAlien) == 1);
  CHECK(at(obs, 0, 0, kAlienLeft) == 1);
  // At column 0 moving left, the next move turns the block right and steps it down a row.
  for (int t = 0; t < 12; ++t) env.step(kNoop, obs);
  CHECK(at(obs, 0, 0, kAlien) == 0);
  CHECK(at(obs, 1, 0, kAlien) == 1);
  CHECK(at(obs, 4, 5, kAlien) == 1);
  CHECK(count(obs, kAlienLeft) == 0);
  CHECK(count(obs, kAlienRight) == count(obs, kAlien));
  CHECK(env.game_state().alien_dir == 1);
  // With three aliens left the block moves every third step: the period is min(#aliens, 12).
  SpaceInvadersState s = quiet(5);
  s.aliens[0][0] = false;
  s.aliens[2][4] = s.aliens[2][5] = s.aliens[2][6] = true;
  s.alien_move_timer = 0;
  Crafted c(s);
  c.step(kNoop);
  CHECK(c.state().aliens[2][3]);
  c.step(kNoop);
  c.step(kNoop);
  CHECK(c.state().aliens[2][3]);
  c.step(kNoop);
  CHECK(c.state().aliens[2][2]);
}

TEST_CASE("the SpaceInvaders alien nearest the cannon shoots from its column's lowest alien") {
  // Columns 4 and 6 are both one away from the cannon at 5: the lower column, 4, wins.
  SpaceInvadersState s = quiet(5);
  s.aliens[0][0] = false;
  s.aliens[0][4] = s.aliens[2][4] = true;
  s.aliens[3][6] = true;
  s.alien_shot_timer = 0;
  Crafted c(s);
  c.step(kNoop);
  CHECK(count(c.state().enemy_bullets) == 1);
  CHECK(c.state().enemy_bullets[2][4]);
  CHECK(c.state().alien_shot_timer == 9);
  // The bullet falls a row per step and leaves past row 9; the next shot is 11 steps later.
  c.step(kNoop);
  CHECK(c.state().enemy_bullets[3][4]);
  for (int t = 0; t < 6; ++t) c.step(kNoop);
  CHECK(c.state().enemy_bullets[9][4]);
  c.step(kNoop);
  CHECK(count(c.state().enemy_bullets) == 0);
  c.step(kNoop);
  CHECK(count(c.state().enemy_bullets) == 0);
  c.step(kNoop);
  CHECK(count(c.state().enemy_bullets) == 1);
  CHECK(c.state().enemy_bullets[2][4]);
  // The cannon's own column comes first.
  SpaceInvadersState own = quiet(5);
  own.aliens[0][5] = true;
  own.aliens[3][4] = true;
  own.alien_shot_timer = 0;
  Crafted d(own);
  d.step(kNoop);
  CHECK(d.state().enemy_bullets[0][5]);
  CHECK(count(d.state().enemy_bullets) == 1);
}

TEST_CASE("an enemy bullet or an alien reaching the SpaceInvaders cannon ends the episode") {
  SUBCASE("a bullet falling onto the cannon") {
    SpaceInvadersState s = quiet(5);
    s.enemy_bullets[8][5] = true;
    Crafted c(s);
    const StepResult r = c.step(kNoop);
    CHECK(r.terminated);
    CHECK_FALSE(r.truncated);
    CHECK_THROWS_AS(c.step(kNoop), std::logic_error);
  }
  SUBCASE("the cannon moves before the bullets fall, so stepping aside escapes") {
    SpaceInvadersState s = quiet(5);
    s.enemy_bullets[8][5] = true;
    Crafted c(s);
    CHECK_FALSE(c.step(kLeft).terminated);
    CHECK(count(c.state().enemy_bullets) == 1);
    CHECK_FALSE(c.step(kNoop).terminated);
    CHECK(count(c.state().enemy_bullets) == 0);  // row 9 leaves the grid, no wrap to row 0
  }
  SUBCASE("an alien moving sideways onto the cannon") {
    SpaceInvadersState s = quiet(5);
    s.aliens[9][4] = true;
    s.alien_dir = 1;
    s.alien_move_timer = 0;
    Crafted c(s);
    CHECK(c.step(kNoop).terminated);
  }
  SUBCASE("the block turning at an edge with an alien on row 9, away from the cannon") {
    SpaceInvadersState s = quiet(5);
    s.aliens[9][0] = true;
    s.alien_move_timer = 0;
    Crafted c(s);
    CHECK(c.step(kNoop).terminated);
  }
  SUBCASE("the step goes on after the end: a kill on the final step still scores") {
    SpaceInvadersState s = quiet(5);
    s.enemy_bullets[8][5] = true;
    s.aliens[2][2] = true;
    s.friendly_bullets[3][2] = true;
    Crafted c(s);
    const StepResult r = c.step(kNoop);
    CHECK(r.terminated);
    CHECK(r.reward == 1);
  }
}

TEST_CASE("SpaceInvaders crafted states are checked field by field") {
  SpaceInvaders env{exact()};
  Obs obs(600);
  env.reset(1, obs);
  SpaceInvadersState s = quiet(5);
  s.pos = 10;
  CHECK_THROWS_WITH_AS(env.set_game_state(s), doctest::Contains("pos = 10"), std::invalid_argument);
  s = quiet(5);
  s.alien_dir = 0;
  CHECK_THROWS_WITH_AS(env.set_game_state(s), doctest::Contains("alien_dir"),
                       std::invalid_argument);
  s = quiet(5);
  s.aliens[0][0] = false;
  CHECK_THROWS_WITH_AS(env.set_game_state(s), doctest::Contains("aliens"), std::invalid_argument);
  s = quiet(5);
  s.shot_timer = -1;
  CHECK_THROWS_AS(env.set_game_state(s), std::invalid_argument);
}

TEST_CASE("SpaceInvaders offers the minimal set n, l, r, f and the full six-action set") {
  MinAtarOptions o = exact();
  o.minimal_action_set = true;
  SpaceInvaders minimal{o};
  CHECK(minimal.action_space().n == 4);
  CHECK(minimal.action_map() == std::vector<int>{kNoop, kLeft, kRight, kFire});
  Obs obs(600);
  minimal.reset(1, obs);
  minimal.set_game_state(quiet(5));
  minimal.step(1, obs);
  CHECK(minimal.game_state().pos == 4);
  minimal.step(2, obs);
  CHECK(minimal.game_state().pos == 5);
  minimal.step(3, obs);
  CHECK(minimal.game_state().friendly_bullets[8][5]);

  SpaceInvaders full{exact()};
  CHECK(full.action_space().n == 6);
  full.reset(1, obs);
  full.set_game_state(quiet(5));
  full.step(kRight, obs);
  CHECK(full.game_state().pos == 6);
  full.step(kUp, obs);
  full.step(kDown, obs);
  CHECK(full.game_state().pos == 6);
  CHECK(count(full.game_state().friendly_bullets) == 0);
  full.step(kFire, obs);
  CHECK(full.game_state().friendly_bullets[8][6]);
  CHECK(orthorl::envs::make_space_invaders(o)->id() == "SpaceInvaders-MinAtar");
}

TEST_CASE(
    "SpaceInvaders passes the env checker with the full action set, over 1000-step trajectories") {
  // Its seed checks compare 1000-step trajectories.
  orthorl::envs::CheckOptions opt;
  opt.trajectory_steps = 1000;
  orthorl::test::check_full_action_set<SpaceInvaders>(opt);
}

TEST_CASE("SpaceInvaders observations stay inside the space over thousands of random steps") {
  for (bool minimal : {true, false}) {
    const auto play = orthorl::test::random_play<SpaceInvaders>(
        minimal, 20000,
        [](const SpaceInvaders& env, const Obs& obs, const orthorl::envs::StepResult&) {
          REQUIRE(count(obs, kCannon) == 1);
          REQUIRE(at(obs, 9, env.game_state().pos, kCannon) == 1);
          REQUIRE(count(obs, kAlien) >= 1);
          REQUIRE(count(obs, kAlienLeft) + count(obs, kAlienRight) == count(obs, kAlien));
          REQUIRE((count(obs, kAlienLeft) == 0 || count(obs, kAlienRight) == 0));
        });
    CHECK(play.episodes > 20);
    CHECK(play.reward > 0);
  }
}

TEST_CASE("SpaceInvaders sticky actions repeat the last executed action, also across reset") {
  // The game draws nothing, so the env's stream holds only the sticky draws: replay it and
  // predict every executed action. The cannon's move and a new shot tell what was executed.
  MinAtarOptions o;
  o.sticky_action_prob = 0.3;
  SpaceInvaders env{o};  // minimal set n, l, r, f
  Obs obs(600);
  constexpr int kFullOf[4] = {kNoop, kLeft, kRight, kFire};
  auto executed = [&](int agent_action) {
    env.set_game_state(quiet(5));
    env.step(agent_action, obs);
    const SpaceInvadersState& s = env.game_state();
    if (s.friendly_bullets[8][5]) return kFire;
    return s.pos == 4 ? kLeft : s.pos == 6 ? kRight : kNoop;
  };
  orthorl::test::check_sticky_replay(0.3, kFullOf, 21, 5, kNoop, executed,
                                     [&](std::optional<uint64_t> seed) { env.reset(seed, obs); });
  // With probability 1 the first executed action, no-op, is repeated for ever.
  o.sticky_action_prob = 1;
  SpaceInvaders stuck{o};
  stuck.reset(2, obs);
  for (int t = 0; t < 50; ++t) {
    stuck.set_game_state(quiet(5));
    stuck.step(t % 3 + 1, obs);
    REQUIRE(stuck.game_state().pos == 5);
    REQUIRE(count(stuck.game_state().friendly_bullets) == 0);
  }
}

TEST_CASE(
    "SpaceInvaders's random-policy return and length agree with MinAtar's within sampling error, "
    "both action sets") {
  // Sticky 0.1, ramping on; the minimal set n, l, r, f and the full six.
  for (const char* set : {"minimal", "full"})
    orthorl::test::check_random_policy_against_minatar("SpaceInvaders-MinAtar", set);
}
