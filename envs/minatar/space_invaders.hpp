// SpaceInvaders-MinAtar, following kenjyoung/MinAtar v1.0.15
// minatar/environments/space_invaders.py as described in REFERENCES.md section 4.5.
// Channels: cannon 0, alien 1, alien_left 2, alien_right 3, friendly_bullet 4, enemy_bullet 5.
// The cannon on row 9 shoots upwards at a block of 24 aliens that sweeps sideways, steps down
// at an edge and shoots back; +1 per alien hit; an alien or an alien's bullet on the cannon ends
// the episode. A cleared wave respawns, faster by one step per move when ramping (down to 6).
// The game itself draws no random numbers: only the sticky actions are random.
#pragma once

#include <array>

#include "envs/minatar/minatar_archive.hpp"
#include "envs/minatar/minatar_env.hpp"

namespace orthorl::envs {

// Space Invaders' mutable state. Maps are indexed [y][x], row 0 at the top.
struct SpaceInvadersState {
  using Map = std::array<std::array<bool, MinAtarEnv::kGrid>, MinAtarEnv::kGrid>;

  int pos = 5;                // the cannon's column; the cannon lives on row 9
  Map aliens{};               // alien cells
  Map friendly_bullets{};     // the cannon's bullets, one row up per step
  Map enemy_bullets{};        // the aliens' bullets, one row down per step
  int alien_dir = -1;         // -1 moving left, +1 moving right
  int move_interval = 12;     // the block's move period cap; ramping lowers it towards 6
  int alien_move_timer = 12;  // steps until the block moves
  int alien_shot_timer = 10;  // steps until the nearest alien shoots
  int shot_timer = 0;         // the cannon's cool-down
  int ramp_index = 0;         // waves cleared with a speed-up

  // Every field by name, for checkpoints (minatar_archive.hpp).
  template <typename Archive>
  void archive(Archive& ar) {
    ar("pos", pos);
    archive_grid(ar, "aliens", aliens);
    archive_grid(ar, "friendly_bullets", friendly_bullets);
    archive_grid(ar, "enemy_bullets", enemy_bullets);
    ar("alien_dir", alien_dir)("move_interval", move_interval);
    ar("alien_move_timer", alien_move_timer)("alien_shot_timer", alien_shot_timer);
    ar("shot_timer", shot_timer)("ramp_index", ramp_index);
  }
};

class SpaceInvaders : public MinAtarEnv {
 public:
  explicit SpaceInvaders(const MinAtarOptions& opt = {});

  // The game's internals, for crafted tests; set_game_state checks every field's range.
  const SpaceInvadersState& game_state() const { return s_; }
  void set_game_state(const SpaceInvadersState& s);

 protected:
  void game_reset() override;
  double game_step(int full_action, bool& terminal) override;
  void game_observe(std::span<float> obs) const override;
  void archive_game(Archive& ar) override;

 private:
  SpaceInvadersState s_;
};

}  // namespace orthorl::envs
