// Breakout-MinAtar, following kenjyoung/MinAtar v1.0.15 minatar/environments/breakout.py as
// described in REFERENCES.md section 4.2. Channels: paddle 0, ball 1, trail 2, brick 3. The
// ball moves diagonally one cell per step, bounces off the walls, the bricks (rows 1-3) and the
// paddle (row 9); a brick is worth +1, and the episode ends when the ball reaches row 9 missed.
#pragma once

#include <array>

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

  // Every field in a fixed order, for snapshots (minatar_snapshot.hpp); S is this type or const.
  template <typename S, typename F>
  static void visit(S& s, F&& f) {
    f(s.paddle);
    f(s.ball_x);
    f(s.ball_y);
    f(s.ball_dir);
    f(s.last_x);
    f(s.last_y);
    f(s.strike);
    for (auto& row : s.bricks)
      for (auto& b : row) f(b);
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
  void game_snapshot(std::string& out) const override;
  void game_restore(SnapshotReader& in) override;

 private:
  BreakoutState s_;
};

}  // namespace orthorl::envs
