// Freeway-MinAtar: the rules on crafted situations (MinAtar v1.0.15 as REFERENCES.md 4.3
// describes it), determinism, the spaces, sticky actions, both action sets, and the
// uniform-random policy's statistics (fixed 2501-step episodes) against the reference's.
#include <doctest/doctest.h>

#include "minatar_play.hpp"
#include "minatar_reference.hpp"
#include "sticky_actions.hpp"

#include <cstdlib>
#include <stdexcept>
#include <vector>

#include "envs/checker.hpp"
#include "envs/minatar/freeway.hpp"
#include "envs/minatar/games.hpp"

namespace {

using orthorl::Rng;
using orthorl::envs::Freeway;
using orthorl::envs::FreewayCar;
using orthorl::envs::FreewayState;
using orthorl::envs::MinAtarOptions;
using Obs = std::vector<float>;

constexpr int kChicken = 0, kCar = 1;
constexpr int kFullNoop = 0, kFullUp = 2, kFullDown = 4;

float at(const Obs& obs, int y, int x, int c) { return obs[(y * 10 + x) * 7 + c]; }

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

// Cars that stay clear of column 4 for a while: all in column 9, slow, moving right.
FreewayState quiet(int pos, int move_timer = 0) {
  FreewayState s;
  s.pos = pos;
  s.move_timer = move_timer;
  for (int i = 0; i < FreewayState::kCars; ++i) s.cars[i] = FreewayCar{9, i + 1, 5, 5};
  return s;
}

// A fresh env in the given state, ready to step.
struct Crafted {
  Freeway env{exact()};
  Obs obs = Obs(700);
  explicit Crafted(const FreewayState& s) {
    env.reset(1, obs);
    env.set_game_state(s);
  }
  orthorl::envs::StepResult step(int full_action) { return env.step(full_action, obs); }
};

}  // namespace

TEST_CASE("Freeway reset puts eight cars in column 0, one per lane, with speeds 1 to 5 both ways") {
  Freeway env{MinAtarOptions{}};
  Obs obs(700);
  int speed_seen[11] = {};
  for (uint64_t seed = 0; seed < 40; ++seed) {
    env.reset(seed, obs);
    const FreewayState& s = env.game_state();
    CHECK(s.pos == 9);
    CHECK(s.move_timer == 3);
    CHECK(s.terminate_timer == 2500);
    CHECK(at(obs, 9, 4, kChicken) == 1);
    CHECK(count(obs, kCar) == 8);
    for (int i = 0; i < FreewayState::kCars; ++i) {
      const FreewayCar& c = s.cars[i];
      REQUIRE(c.x == 0);
      REQUIRE(c.y == i + 1);
      REQUIRE(std::abs(c.speed) >= 1);
      REQUIRE(std::abs(c.speed) <= 5);
      CHECK(c.timer == std::abs(c.speed));
      speed_seen[c.speed + 5] += 1;
      // The trail is behind the car, wrapped, on the channel of its speed.
      CHECK(at(obs, c.y, 0, kCar) == 1);
      CHECK(at(obs, c.y, c.speed > 0 ? 9 : 1, 1 + std::abs(c.speed)) == 1);
    }
  }
  for (int v = -5; v <= 5; ++v) CHECK((v == 0) == (speed_seen[v + 5] == 0));
}

TEST_CASE("Freeway draws the eight speeds first, then the eight directions") {
  // After reset(seed) the env's stream is Rng(seed) and reset is its first use.
  for (uint64_t seed = 0; seed < 20; ++seed) {
    Freeway env{MinAtarOptions{}};
    Obs obs(700);
    env.reset(seed, obs);
    Rng replica(seed);
    int speed[8];
    for (int& v : speed) v = 1 + int(replica.integer(5));
    for (int& v : speed)
      if (replica.uniform() < 0.5) v = -v;
    for (int i = 0; i < 8; ++i) CHECK(env.game_state().cars[i].speed == speed[i]);
  }
}

TEST_CASE("the Freeway chicken moves at most once every three steps, and not in the first three") {
  Freeway env{exact()};
  Obs obs(700);
  env.reset(3, obs);
  FreewayState s = quiet(9, 3);
  env.set_game_state(s);
  std::vector<int> rows;
  for (int t = 0; t < 10; ++t) {
    env.step(kFullUp, obs);
    rows.push_back(env.game_state().pos);
  }
  CHECK(rows == std::vector<int>{9, 9, 9, 8, 8, 8, 7, 7, 7, 6});
  // Down is clamped at row 9 but still starts the cool-down.
  Crafted c(quiet(9, 0));
  c.step(kFullDown);
  CHECK(c.env.game_state().pos == 9);
  CHECK(c.env.game_state().move_timer == 2);
}

TEST_CASE("a Freeway crossing scores, sends the chicken back and re-draws speeds, not positions") {
  FreewayState s = quiet(1, 0);
  for (int i = 0; i < FreewayState::kCars; ++i) s.cars[i] = FreewayCar{i, i + 1, 4, -4};
  Crafted c(s);
  const auto r = c.step(kFullUp);
  CHECK(r.reward == 1);
  CHECK_FALSE(r.terminated);
  const FreewayState& t = c.env.game_state();
  CHECK(t.pos == 9);
  int redrawn = 0;
  for (int i = 0; i < FreewayState::kCars; ++i) {
    CHECK(t.cars[i].x == i);
    CHECK(t.cars[i].y == i + 1);
    // The new timer is |speed|, counted down once by this step's car update.
    CHECK(t.cars[i].timer == std::abs(t.cars[i].speed) - 1);
    redrawn += t.cars[i].speed != -4;
  }
  CHECK(redrawn > 0);
}

TEST_CASE("a Freeway car on the chicken sends it back to row 9 without ending the episode") {
  SUBCASE("the chicken steps into a waiting car") {
    FreewayState s = quiet(6, 0);
    s.cars[4] = FreewayCar{4, 5, 3, 3};
    Crafted c(s);
    const auto r = c.step(kFullUp);
    CHECK(c.env.game_state().pos == 9);
    CHECK_FALSE(r.terminated);
    CHECK(r.reward == 0);
  }
  SUBCASE("a car drives onto the chicken") {
    FreewayState s = quiet(5, 3);
    s.cars[4] = FreewayCar{3, 5, 0, 1};
    Crafted c(s);
    c.step(kFullNoop);
    CHECK(c.env.game_state().cars[4].x == 4);
    CHECK(c.env.game_state().pos == 9);
  }
  SUBCASE("a car beside the chicken does nothing") {
    FreewayState s = quiet(5, 3);
    s.cars[4] = FreewayCar{3, 5, 2, 1};
    Crafted c(s);
    c.step(kFullNoop);
    CHECK(c.env.game_state().pos == 5);
  }
}

TEST_CASE("a Freeway car moves one cell every |speed| + 1 steps and wraps at the edges") {
  FreewayState s = quiet(9, 3);
  s.cars[0] = FreewayCar{8, 1, 2, 2};   // right, speed 2
  s.cars[1] = FreewayCar{0, 2, 0, -3};  // left, speed 3, due now
  Crafted c(s);
  std::vector<int> right, left;
  for (int t = 0; t < 9; ++t) {
    c.step(kFullNoop);
    right.push_back(c.env.game_state().cars[0].x);
    left.push_back(c.env.game_state().cars[1].x);
  }
  CHECK(right == std::vector<int>{8, 8, 9, 9, 9, 0, 0, 0, 1});
  CHECK(left == std::vector<int>{9, 9, 9, 9, 8, 8, 8, 8, 7});
  // The trails: behind a right-mover at x = 0 is x = 9; behind a left-mover at x = 7 is x = 8.
  CHECK(at(c.obs, 1, 1, kCar) == 1);
  CHECK(at(c.obs, 1, 0, 1 + 2) == 1);
  CHECK(at(c.obs, 2, 7, kCar) == 1);
  CHECK(at(c.obs, 2, 8, 1 + 3) == 1);
}

TEST_CASE("a Freeway episode terminates on its 2501st step, and a step cap truncates it earlier") {
  Freeway env{MinAtarOptions{}};
  Obs obs(700);
  Rng actions(5, Rng::kStreamAgent);
  env.reset(8, obs);
  int t = 0;
  for (bool done = false; !done;) {
    const auto r = env.step(int(actions.integer(3)), obs);
    ++t;
    done = r.done();
    if (done) {
      CHECK(r.terminated);
      CHECK_FALSE(r.truncated);
    }
  }
  CHECK(t == 2501);
  CHECK_THROWS_AS(env.step(0, obs), std::logic_error);
  MinAtarOptions o;
  o.max_episode_steps = 100;
  Freeway capped{o};
  capped.reset(8, obs);
  for (int k = 1; k <= 100; ++k) {
    const auto r = capped.step(0, obs);
    REQUIRE(r.truncated == (k == 100));
    REQUIRE_FALSE(r.terminated);
  }
  CHECK_THROWS_AS(capped.step(0, obs), std::logic_error);
}

TEST_CASE("Freeway's crafted states are checked field by field") {
  Crafted c(quiet(5));
  FreewayState s = quiet(5);
  s.cars[2].speed = 0;
  CHECK_THROWS_AS(c.env.set_game_state(s), std::invalid_argument);
  s = quiet(5);
  s.cars[2].y = 9;
  CHECK_THROWS_AS(c.env.set_game_state(s), std::invalid_argument);
  s = quiet(10);
  CHECK_THROWS_AS(c.env.set_game_state(s), std::invalid_argument);
}

TEST_CASE("Freeway offers the minimal set n, u, d and the full six-action set") {
  Freeway minimal{MinAtarOptions{}};
  CHECK(minimal.action_space().n == 3);
  CHECK(minimal.action_map() == std::vector<int>{0, 2, 4});
  CHECK(minimal.observation_space().shape == std::vector<int>{10, 10, 7});
  MinAtarOptions o;
  o.minimal_action_set = false;
  CHECK(Freeway{o}.action_space().n == 6);
  // Minimal action 1 is up; full l, r, f do nothing.
  o.sticky_action_prob = 0;
  o.minimal_action_set = true;
  Freeway m{o};
  Obs obs(700);
  m.reset(1, obs);
  m.set_game_state(quiet(5));
  m.step(1, obs);
  CHECK(m.game_state().pos == 4);
  for (int a : {1, 3, 5}) {
    Crafted c(quiet(5));
    c.step(a);
    CHECK(c.env.game_state().pos == 5);
  }
}

TEST_CASE("Freeway passes the env checker with the full action set") {
  orthorl::test::check_full_action_set<Freeway>();
}

TEST_CASE("Freeway observations stay inside the space over thousands of random steps") {
  for (bool minimal : {true, false}) {
    const auto play = orthorl::test::random_play<Freeway>(
        minimal, 2 * 2501, [](const Freeway&, const Obs& obs, const orthorl::envs::StepResult& r) {
          REQUIRE(count(obs, kChicken) == 1);
          REQUIRE(count(obs, kCar) == 8);
          int trails = 0;
          for (int c = 2; c < 7; ++c) trails += count(obs, c);
          REQUIRE(trails == 8);
          REQUIRE(r.reward <= 1);
        });
    CHECK(play.episodes == 2);
    CHECK(play.reward < 10);
  }
}

TEST_CASE("Freeway's sticky actions repeat the last executed action, also across reset") {
  MinAtarOptions o;
  o.sticky_action_prob = 0.5;
  Freeway env{o};
  Obs obs(700);
  env.reset(9, obs);
  // The chicken's move from row 5 tells the executed action: -1 up, 0 none, +1 down.
  auto executed = [&](int agent_action) {
    env.set_game_state(quiet(5, 0));
    env.step(agent_action, obs);
    return env.game_state().pos - 5;
  };
  constexpr int kMove[3] = {0, -1, +1};  // minimal actions n, u, d
  // After executing down, reset, then ask for up: down is repeated, never a no-op.
  orthorl::test::check_sticky_statistics(
      kMove, executed, [&] { env.reset(std::nullopt, obs); }, 2, 1);
}

TEST_CASE(
    "Freeway's random-policy return and length agree with MinAtar's within sampling error, "
    "both action sets") {
  // Sticky 0.1, no ramping; the minimal set n, u, d and the full six. Every episode
  // lasts 2501 steps on both sides, so the lengths must agree exactly.
  for (const char* set : {"minimal", "full"})
    orthorl::test::check_random_policy_against_minatar("Freeway-MinAtar", set);
}
