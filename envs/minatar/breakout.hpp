// Breakout-MinAtar, following kenjyoung/MinAtar v1.0.15 minatar/environments/breakout.py as
// described in REFERENCES.md section 4.2. Channels: paddle 0, ball 1, trail 2, brick 3. The
// ball moves diagonally one cell per step, bounces off the walls, the bricks (rows 1-3) and the
// paddle (row 9); a brick is worth +1, and the episode ends when the ball reaches row 9 missed.
#pragma once

#include <array>

#include "envs/minatar/minatar_archive.hpp"
#include "envs/minatar/minatar_env.hpp"

namespace orthorl::envs {

// Breakout's mutable state. Ball directions: 0 = up-left, 1 = up-right, 2 = down-right,
// 3 = down-left (up is towards row 0).
struct BreakoutState {
  int paddle = 4;              // paddle column; the paddle lives on row 9
  int ball_x = 0, ball_y = 3;  // the ball's cell
  int ball_dir = 2;            // one of the four diagonal directions above
  int last_x = 0, last_y = 3;  // the ball's previous cell, drawn as the trail
  bool strike = false;         // the ball touched a brick on the previous step
  std::array<std::array<bool, MinAtarEnv::kGrid>, MinAtarEnv::kGrid> bricks{};  // [y][x]

  // Every field by name, for checkpoints (minatar_archive.hpp).
  template <typename Archive>
  void archive(Archive& ar) {
    ar("paddle", paddle)("ball_x", ball_x)("ball_y", ball_y)("ball_dir", ball_dir);
    ar("last_x", last_x)("last_y", last_y)("strike", strike);
    archive_grid(ar, "bricks", bricks);
  }
};

class Breakout : public MinAtarEnv {
 public:
  explicit Breakout(const MinAtarOptions& opt = {});

  // The game's internals, for crafted tests; set_game_state checks every field's range.
  const BreakoutState& game_state() const { return s_; }
  void set_game_state(const BreakoutState& s);

 protected:
  void game_reset() override;
  double game_step(int full_action, bool& terminal) override;
  void game_observe(std::span<float> obs) const override;
  void archive_game(Archive& ar) override;

 private:
  BreakoutState s_;
};

}  // namespace orthorl::envs
