// Asterix-MinAtar, following kenjyoung/MinAtar v1.0.15 minatar/environments/asterix.py as
// described in REFERENCES.md section 4.4. Channels: player 0, enemy 1, trail 2, gold 3.
// Enemies and gold cross rows 1..8 horizontally; gold is worth +1, touching an enemy ends the
// episode; with ramping, spawns and moves speed up over time.
#pragma once

#include <array>

#include "envs/minatar/minatar_archive.hpp"
#include "envs/minatar/minatar_env.hpp"

namespace orthorl::envs {

// One entity slot; slot i travels along row i + 1.
struct AsterixEntity {
  bool alive = false;  // the slot holds an entity
  int x = 0;           // its column
  bool lr = false;     // true: moves right (spawned at x = 0); false: moves left (x = 9)
  bool gold = false;   // true: gold, false: an enemy

  // Every field by name, for checkpoints (minatar_archive.hpp).
  template <typename Archive>
  void archive(Archive& ar) {
    ar("alive", alive)("x", x)("lr", lr)("gold", gold);
  }
};

// Asterix's mutable state.
struct AsterixState {
  static constexpr int kSlots = 8;
  int player_x = 5, player_y = 5;
  std::array<AsterixEntity, kSlots> entities{};
  int spawn_speed = 10, spawn_timer = 10;  // a spawn every spawn_speed steps
  int move_speed = 5, move_timer = 5;      // entities move every move_speed steps
  int ramp_timer = 100;                    // steps until the next difficulty ramp
  int ramp_index = 0;                      // ramps so far

  // Every field by name, for checkpoints (minatar_archive.hpp).
  template <typename Archive>
  void archive(Archive& ar) {
    ar("player_x", player_x)("player_y", player_y);
    archive_array(ar, "entities", entities);
    ar("spawn_speed", spawn_speed)("spawn_timer", spawn_timer);
    ar("move_speed", move_speed)("move_timer", move_timer);
    ar("ramp_timer", ramp_timer)("ramp_index", ramp_index);
  }
};

class Asterix : public MinAtarEnv {
 public:
  explicit Asterix(const MinAtarOptions& opt = {});

  // The game's internals, for crafted tests; set_game_state checks every field's range.
  const AsterixState& game_state() const { return s_; }
  void set_game_state(const AsterixState& s);

 protected:
  void game_reset() override;
  double game_step(int full_action, bool& terminal) override;
  void game_observe(std::span<float> obs) const override;
  void archive_game(Archive& ar) override;

 private:
  void spawn_entity();

  AsterixState s_;
};

}  // namespace orthorl::envs
