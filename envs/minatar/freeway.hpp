// Freeway-MinAtar, following kenjyoung/MinAtar v1.0.15 minatar/environments/freeway.py as
// described in REFERENCES.md section 4.3. Channels: chicken 0, car 1, speed1..speed5 = 2..6.
// The chicken (column 4) crosses eight lanes of cars from row 9 to row 0 for +1 a crossing; a
// car sends it back to row 9; the episode ends after 2501 steps.
#pragma once

#include <array>

#include "envs/minatar/minatar_archive.hpp"
#include "envs/minatar/minatar_env.hpp"

namespace orthorl::envs {

// One car: its cell, the steps left before it moves, and its signed speed (+ moves right).
struct FreewayCar {
  int x = 0, y = 1;
  int timer = 1;  // moves when 0, then restarts at |speed|: one move every |speed| + 1 steps
  int speed = 1;  // in {-5..-1, 1..5}

  // Every field by name, for checkpoints (minatar_archive.hpp).
  template <typename Archive>
  void archive(Archive& ar) {
    ar("x", x)("y", y)("timer", timer)("speed", speed);
  }
};

// Freeway's mutable state.
struct FreewayState {
  static constexpr int kCars = 8;  // one car per lane, lanes on rows 1..8
  int pos = 9;                     // the chicken's row
  int move_timer = 3;              // steps before the chicken may move again
  int terminate_timer = 2500;      // the episode ends when it drops below 0
  std::array<FreewayCar, kCars> cars{};

  // Every field by name, for checkpoints (minatar_archive.hpp).
  template <typename Archive>
  void archive(Archive& ar) {
    ar("pos", pos)("move_timer", move_timer)("terminate_timer", terminate_timer);
    archive_array(ar, "cars", cars);
  }
};

class Freeway : public MinAtarEnv {
 public:
  explicit Freeway(const MinAtarOptions& opt = {});

  // The game's internals, for crafted tests; set_game_state checks every field's range.
  const FreewayState& game_state() const { return s_; }
  void set_game_state(const FreewayState& s);

 protected:
  void game_reset() override;
  double game_step(int full_action, bool& terminal) override;
  void game_observe(std::span<float> obs) const override;
  void archive_game(Archive& ar) override;

 private:
  void randomize_cars(bool initialize);

  FreewayState s_;
};

}  // namespace orthorl::envs
