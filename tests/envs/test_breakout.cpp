// Breakout-MinAtar: the rules on crafted situations (MinAtar v1.0.15 as REFERENCES.md 4.2
// describes it), determinism, the spaces, sticky actions, both action sets, and the
// uniform-random policy's statistics against the reference implementation's.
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
#include "envs/minatar/breakout.hpp"
#include "envs/minatar/games.hpp"

namespace {

using orthorl::Rng;
using orthorl::envs::Breakout;
using orthorl::envs::BreakoutState;
using orthorl::envs::MinAtarOptions;
using Obs = std::vector<float>;

constexpr int kPaddle = 0, kBall = 1, kTrail = 2, kBrick = 3;

float at(const Obs& obs, int y, int x, int c) { return obs[(y * 10 + x) * 4 + c]; }

int count(const Obs& obs, int c) {
  int n = 0;
  for (int y = 0; y < 10; ++y)
    for (int x = 0; x < 10; ++x) n += at(obs, y, x, c) > 0.5f;
  return n;
}

// No sticky actions and the full action set, so that an action is executed as given.
MinAtarOptions exact() {
  MinAtarOptions o;
  o.sticky_action_prob = 0;
  o.minimal_action_set = false;
  return o;
}

// A state with no bricks and the ball at (x, y) moving in direction dir.
BreakoutState ball_at(int x, int y, int dir, int paddle = 4) {
  BreakoutState s;
  s.ball_x = s.last_x = x;
  s.ball_y = s.last_y = y;
  s.ball_dir = dir;
  s.paddle = paddle;
  return s;
}

// A fresh env in the given state, ready to step.
struct Crafted {
  Breakout env{exact()};
  Obs obs = Obs(400);
  explicit Crafted(const BreakoutState& s) {
    env.reset(1, obs);
    env.set_game_state(s);
  }
  orthorl::envs::StepResult step(int full_action) { return env.step(full_action, obs); }
};

}  // namespace

TEST_CASE("Breakout reset puts the ball on row 3 at an edge moving down under three brick rows") {
  Breakout env{MinAtarOptions{}};
  Obs obs(400);
  int left = 0, right = 0;
  for (uint64_t seed = 0; seed < 64; ++seed) {
    env.reset(seed, obs);
    const BreakoutState& s = env.game_state();
    REQUIRE(s.ball_y == 3);
    REQUIRE(((s.ball_x == 0 && s.ball_dir == 2) || (s.ball_x == 9 && s.ball_dir == 3)));
    (s.ball_x == 0 ? left : right) += 1;
    CHECK(at(obs, 3, s.ball_x, kBall) == 1);
    CHECK(at(obs, 3, s.ball_x, kTrail) == 1);
    CHECK(at(obs, 9, 4, kPaddle) == 1);
    CHECK(count(obs, kBrick) == 30);
    for (int x = 0; x < 10; ++x) CHECK(at(obs, 1, x, kBrick) + at(obs, 3, x, kBrick) == 2);
  }
  CHECK(left > 10);
  CHECK(right > 10);
  // The start is the first draw of the stream: integer(2) == 1 starts at the right edge.
  for (uint64_t seed = 0; seed < 20; ++seed) {
    env.reset(seed, obs);
    Rng replica(seed);
    CHECK(env.game_state().ball_x == (replica.integer(2) == 1 ? 9 : 0));
  }
}

TEST_CASE(
    "a Breakout brick hit scores once, removes the brick and bounces back to the ball's row") {
  BreakoutState s = ball_at(5, 4, 0);
  s.bricks[3][4] = true;
  Crafted c(s);
  const auto r = c.step(0);
  CHECK(r.reward == 1);
  CHECK_FALSE(r.terminated);
  const BreakoutState& t = c.env.game_state();
  CHECK_FALSE(t.bricks[3][4]);
  CHECK(t.ball_x == 4);
  CHECK(t.ball_y == 4);
  CHECK(t.ball_dir == 3);
  CHECK(t.strike);
  CHECK(at(c.obs, 4, 4, kBall) == 1);
  CHECK(at(c.obs, 4, 5, kTrail) == 1);
  CHECK(count(c.obs, kBrick) == 0);
  // The next step touches nothing and re-arms the strike.
  CHECK(c.step(0).reward == 0);
  CHECK_FALSE(c.env.game_state().strike);
}

TEST_CASE("right after a Breakout brick hit the ball passes into the next brick without scoring") {
  BreakoutState s = ball_at(5, 4, 0);
  s.bricks[3][4] = true;  // hit first: the ball bounces to (4, 4) moving down-left
  s.bricks[5][3] = true;  // touched next while the strike holds
  Crafted c(s);
  CHECK(c.step(0).reward == 1);
  CHECK(c.step(0).reward == 0);
  const BreakoutState& t = c.env.game_state();
  CHECK(t.bricks[5][3]);
  CHECK(t.ball_x == 3);
  CHECK(t.ball_y == 5);
  CHECK(t.ball_dir == 3);
  CHECK(t.strike);
  // Leaving the brick for an empty cell clears the strike; the brick scores on the next touch.
  CHECK(c.step(0).reward == 0);
  CHECK_FALSE(c.env.game_state().strike);
}

TEST_CASE("Breakout walls reflect the ball: the top flips y, the sides clamp and flip x") {
  SUBCASE("top wall") {
    Crafted c(ball_at(5, 0, 1));
    c.step(0);
    CHECK(c.env.game_state().ball_x == 6);
    CHECK(c.env.game_state().ball_y == 0);
    CHECK(c.env.game_state().ball_dir == 2);
  }
  SUBCASE("right wall") {
    Crafted c(ball_at(9, 5, 1));
    c.step(0);
    CHECK(c.env.game_state().ball_x == 9);
    CHECK(c.env.game_state().ball_y == 4);
    CHECK(c.env.game_state().ball_dir == 0);
  }
  SUBCASE("left wall") {
    Crafted c(ball_at(0, 5, 3));
    c.step(0);
    CHECK(c.env.game_state().ball_x == 0);
    CHECK(c.env.game_state().ball_y == 6);
    CHECK(c.env.game_state().ball_dir == 2);
  }
  SUBCASE("top-left corner flips both") {
    Crafted c(ball_at(0, 0, 0));
    c.step(0);
    CHECK(c.env.game_state().ball_x == 0);
    CHECK(c.env.game_state().ball_y == 0);
    CHECK(c.env.game_state().ball_dir == 2);
  }
}

TEST_CASE("the Breakout paddle catches the ball above it straight back and by its edge reversed") {
  SUBCASE("ball above the paddle: only y flips") {
    Crafted c(ball_at(4, 8, 2, 4));
    const auto r = c.step(0);
    CHECK_FALSE(r.terminated);
    CHECK(c.env.game_state().ball_x == 5);
    CHECK(c.env.game_state().ball_y == 8);
    CHECK(c.env.game_state().ball_dir == 1);
  }
  SUBCASE("ball arriving on the paddle's cell: both components flip") {
    Crafted c(ball_at(3, 8, 2, 4));
    const auto r = c.step(0);
    CHECK_FALSE(r.terminated);
    CHECK(c.env.game_state().ball_x == 4);
    CHECK(c.env.game_state().ball_y == 8);
    CHECK(c.env.game_state().ball_dir == 0);
  }
  SUBCASE("the paddle moves before the ball") {
    Crafted c(ball_at(3, 8, 3, 3));
    CHECK_FALSE(c.step(1).terminated);  // paddle 3 -> 2, the ball arrives at x = 2
    CHECK(c.env.game_state().paddle == 2);
    CHECK(c.env.game_state().ball_dir == 1);
    CHECK(at(c.obs, 9, 2, kPaddle) == 1);
  }
}

TEST_CASE("a missed Breakout ball ends the episode on row 9 and the next step is refused") {
  Crafted c(ball_at(0, 8, 2, 5));
  const auto r = c.step(0);
  CHECK(r.terminated);
  CHECK_FALSE(r.truncated);
  CHECK(r.reward == 0);
  CHECK(at(c.obs, 9, 1, kBall) == 1);
  CHECK_THROWS_AS(c.step(0), std::logic_error);
  // reset starts a new episode.
  c.env.reset(std::nullopt, c.obs);
  CHECK_FALSE(c.step(0).terminated);
}

TEST_CASE("Breakout refills the three brick rows when the ball reaches row 9 with none left") {
  // Elsewhere an empty wall stays empty.
  Crafted c(ball_at(3, 7, 2, 4));
  c.step(0);
  CHECK(count(c.obs, kBrick) == 0);
  // On row 9 the wall is refilled, then the catch is resolved as usual.
  CHECK_FALSE(c.step(0).terminated);
  CHECK(count(c.obs, kBrick) == 30);
  CHECK(c.env.game_state().ball_dir == 1);
  CHECK(c.env.game_state().bricks[2][7]);
  CHECK_FALSE(c.env.game_state().bricks[4][0]);
  // The refill also happens on a miss.
  Crafted miss(ball_at(0, 8, 2, 9));
  CHECK(miss.step(0).terminated);
  CHECK(count(miss.obs, kBrick) == 30);
  // One remaining brick means no refill.
  BreakoutState s = ball_at(4, 8, 2, 4);
  s.bricks[0][0] = true;
  Crafted one(s);
  one.step(0);
  CHECK(count(one.obs, kBrick) == 1);
}

TEST_CASE("Breakout's crafted states are checked field by field") {
  Crafted c(ball_at(4, 4, 0));
  BreakoutState s = ball_at(4, 4, 0);
  s.ball_dir = 4;
  CHECK_THROWS_AS(c.env.set_game_state(s), std::invalid_argument);
  s = ball_at(10, 4, 0);
  CHECK_THROWS_AS(c.env.set_game_state(s), std::invalid_argument);
  s = ball_at(4, 4, 0, -1);
  CHECK_THROWS_AS(c.env.set_game_state(s), std::invalid_argument);
}

TEST_CASE("Breakout offers the minimal set n, l, r and the full six-action set") {
  Breakout minimal{MinAtarOptions{}};
  CHECK(minimal.action_space().n == 3);
  CHECK(minimal.action_map() == std::vector<int>{0, 1, 3});
  CHECK(minimal.observation_space().shape == std::vector<int>{10, 10, 4});
  MinAtarOptions o;
  o.minimal_action_set = false;
  Breakout full{o};
  CHECK(full.action_space().n == 6);
  // Minimal action 2 and full action 3 move the paddle right; full u, d, f do nothing.
  o.sticky_action_prob = 0;
  o.minimal_action_set = true;
  Breakout m{o};
  Obs obs(400);
  m.reset(1, obs);
  m.set_game_state(ball_at(5, 5, 0, 4));
  m.step(2, obs);
  CHECK(m.game_state().paddle == 5);
  CHECK_THROWS_AS(m.step(3, obs), std::invalid_argument);
  for (int a : {2, 4, 5}) {
    Crafted c(ball_at(5, 5, 0, 4));
    c.step(a);
    CHECK(c.env.game_state().paddle == 4);
  }
  Crafted c(ball_at(5, 5, 0, 4));
  c.step(3);
  CHECK(c.env.game_state().paddle == 5);
}

TEST_CASE("Breakout passes the env checker with the full action set") {
  orthorl::test::check_full_action_set<Breakout>();
}

TEST_CASE("Breakout observations stay inside the space over thousands of random steps") {
  for (bool minimal : {true, false}) {
    const auto play = orthorl::test::random_play<Breakout>(
        minimal, 20000, [](const Breakout&, const Obs& obs, const orthorl::envs::StepResult& r) {
          REQUIRE(count(obs, kBall) == 1);
          REQUIRE(count(obs, kPaddle) == 1);
          REQUIRE(count(obs, kTrail) == 1);
          REQUIRE(r.reward <= 1);
        });
    CHECK(play.episodes > 100);
  }
}

TEST_CASE("Breakout's sticky actions repeat the last executed action, also across reset") {
  MinAtarOptions o;
  o.sticky_action_prob = 0.5;
  Breakout env{o};
  Obs obs(400);
  env.reset(9, obs);
  // The paddle's move from column 5 tells the executed action: -1 left, 0 none, +1 right.
  auto executed = [&](int agent_action) {
    BreakoutState s = ball_at(5, 5, 0, 5);
    env.set_game_state(s);
    env.step(agent_action, obs);
    return env.game_state().paddle - 5;
  };
  constexpr int kMove[3] = {0, -1, +1};  // minimal actions n, l, r
  // After executing right, reset, then ask for left: right is repeated, never a no-op.
  orthorl::test::check_sticky_statistics(
      kMove, executed, [&] { env.reset(std::nullopt, obs); }, 2, 1);
}

TEST_CASE(
    "Breakout's random-policy return and length agree with MinAtar's within sampling error, "
    "both action sets") {
  // Sticky 0.1, no ramping in Breakout; the minimal set n, l, r and the full six.
  for (const char* set : {"minimal", "full"})
    orthorl::test::check_random_policy_against_minatar("Breakout-MinAtar", set);
}
