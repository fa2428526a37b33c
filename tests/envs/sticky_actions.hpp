// MinAtar's sticky actions, checked the same way on every game: with probability p a step
// executes the last executed action instead of the agent's, and a reset keeps that action.
// Each game's test supplies how to read the executed action off one step from a fixed state.
#pragma once

#include <doctest/doctest.h>

#include <cstdint>
#include <optional>
#include <span>

#include "tensor/rng.hpp"

namespace orthorl::test {

// For a game whose step may draw other random numbers: sticky probability 0.5, checked by its
// statistics. executed(a) steps from a fixed state with agent action a and returns the move it
// saw; moves[a] is action a's move (moves[0] = 0, the no-op). Every step executes either a or
// the previous move, about half the steps whose action differs repeat, and after `held` has
// been executed and the env reset (reset()), asking for `asked` repeats `held` about half the
// time and never executes a no-op.
template <typename Executed, typename Reset>
void check_sticky_statistics(std::span<const int> moves, Executed executed, Reset reset, int held,
                             int asked) {
  Rng actions(4, Rng::kStreamAgent);
  int prev = 0, differing = 0, repeated = 0;
  for (int t = 0; t < 4000; ++t) {
    const int a = int(actions.integer(moves.size()));
    const int e = executed(a);
    REQUIRE((e == moves[size_t(a)] || e == prev));
    if (moves[size_t(a)] != prev) {
      ++differing;
      repeated += e == prev;
    }
    prev = e;
  }
  CHECK(double(repeated) / differing == doctest::Approx(0.5).epsilon(0.1));
  int carried = 0;
  for (int trial = 0; trial < 200; ++trial) {
    while (executed(held) != moves[size_t(held)]) {
    }
    reset();
    const int e = executed(asked);
    REQUIRE(e != 0);
    carried += e == moves[size_t(held)];
  }
  CHECK(carried > 60);
  CHECK(carried < 140);
}

// For a game whose step from the fixed state draws nothing but the sticky draw, at
// probability p: the env's stream is replayed (Rng(seed).uniform() < p is a sticky step) and
// every executed action predicted exactly, over 3000 steps with a reset every 500, alternately
// continuing the stream (reset(nullopt)) and re-seeding it (reset(seed)). full_of[a] is the
// full-set action that agent action a executes; executed(a) returns the full-set action seen.
template <typename Executed, typename Reset>
void check_sticky_replay(double p, std::span<const int> full_of, uint64_t seed,
                         uint64_t actions_seed, int noop, Executed executed, Reset reset) {
  reset(std::optional<uint64_t>(seed));
  Rng replay(seed);
  Rng actions(actions_seed, Rng::kStreamAgent);
  int last = noop, repeats = 0;
  for (int t = 0; t < 3000; ++t) {
    if (t > 0 && t % 500 == 0) {
      if (t % 1000 == 0) {
        seed += 1;
        reset(std::optional<uint64_t>(seed));
        replay = Rng(seed);
      } else {
        reset(std::optional<uint64_t>());
      }
    }
    const int a = int(actions.integer(full_of.size()));
    const bool sticky = replay.uniform() < p;
    const int predicted = sticky ? last : full_of[size_t(a)];
    REQUIRE(executed(a) == predicted);
    repeats += sticky && predicted != full_of[size_t(a)];
    last = predicted;
  }
  CHECK(repeats > 300);
}

}  // namespace orthorl::test
