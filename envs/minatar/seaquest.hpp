// Seaquest-MinAtar, following kenjyoung/MinAtar v1.0.15 minatar/environments/seaquest.py as
// described in REFERENCES.md section 4.6. Channels: sub_front 0, sub_back 1, friendly_bullet 2,
// trail 3, enemy_bullet 4, enemy_fish 5, enemy_sub 6, oxygen_guage 7, diver_guage 8, diver 9
// (MinAtar's spelling). The player's sub shoots fish and enemy subs (+1 each), picks up divers
// and must surface before its oxygen runs out; surfacing with six divers pays the oxygen left.
// Entities live in fixed-capacity lists that keep MinAtar's list order, since the order
// decides which enemy a bullet hits first.
#pragma once

#include <algorithm>
#include <array>
#include <stdexcept>
#include <string>

#include "envs/minatar/minatar_archive.hpp"
#include "envs/minatar/minatar_env.hpp"

namespace orthorl::envs {

// A moving thing: its cell, its heading and, for the kinds that have them, its timers.
struct SeaquestEntity {
  int x = 0, y = 0;
  bool right = false;  // moving (a bullet: flying) towards larger x
  int move_timer = 0;  // divers, fish and enemy subs: steps until the next move
  int shot_timer = 0;  // enemy subs: steps until the next shot

  // Every field by name, for checkpoints (minatar_archive.hpp).
  template <typename Archive>
  void archive(Archive& ar) {
    ar("x", x)("y", y)("right", right)("move_timer", move_timer)("shot_timer", shot_timer);
  }
};

// A list of at most N entities in insertion order; erase keeps the order of the rest.
template <int N>
struct SeaquestList {
  std::array<SeaquestEntity, N> items{};
  int size = 0;

  static constexpr int capacity() { return N; }
  SeaquestEntity& operator[](int i) { return items[i]; }
  const SeaquestEntity& operator[](int i) const { return items[i]; }
  // Append; a full list is a broken capacity bound, not bad input.
  void push(const SeaquestEntity& e) {
    if (size == N)
      throw std::logic_error("Seaquest-MinAtar: more than " + std::to_string(N) +
                             " entities of one kind");
    items[size++] = e;
  }
  // Remove entry i, shifting the later ones down.
  void erase(int i) {
    std::copy(items.begin() + i + 1, items.begin() + size, items.begin() + i);
    --size;
  }

  // The size, then the entities in use as "0", "1", ... (slots past the size are never read by
  // the game), for checkpoints; a size that does not fit is refused before any entity is read.
  template <typename Archive>
  void archive(Archive& ar) {
    ar("size", size);
    if (ar.reading() && (size < 0 || size > N))
      ar.fail("size",
              std::to_string(size) + " entities stored; this list holds 0 to " + std::to_string(N));
    for (int i = 0; i < size; ++i) ar(std::to_string(i), items[size_t(i)]);
  }
};

// Seaquest's mutable state. The capacities bound what a game can reach: one friendly shot per
// five steps, gone within ten; one diver per 30 steps, gone within 60; at most one enemy spawn
// per step, gone within 60; each enemy sub shooting once per 11 steps, its bullets gone within
// 11.
struct SeaquestState {
  static constexpr int kMaxFriendlyBullets = 4;
  static constexpr int kMaxDivers = 4;
  static constexpr int kMaxEnemies = 64;  // each of fish and subs
  static constexpr int kMaxEnemyBullets = 128;

  int sub_x = 5, sub_y = 0;  // the player's front cell; y stays within rows 0..8
  bool sub_right = false;    // facing right (MinAtar's sub_or)
  int oxygen = 200;          // falls by one per step under water
  int diver_count = 0;       // divers on board; a full rescue leaves -1, as in MinAtar
  SeaquestList<kMaxFriendlyBullets> friendly_bullets;
  SeaquestList<kMaxEnemyBullets> enemy_bullets;
  SeaquestList<kMaxEnemies> fish;
  SeaquestList<kMaxEnemies> subs;
  SeaquestList<kMaxDivers> divers;
  int enemy_spawn_speed = 20;  // the enemy spawn period; ramping lowers it towards 1
  int enemy_spawn_timer = 20;  // steps until the next enemy spawn
  int diver_spawn_timer = 30;  // steps until the next diver spawn
  int move_speed = 5;          // enemies' move timer reload; ramping lowers it towards 2
  int ramp_index = 0;          // surfacings with a speed-up
  int shot_timer = 0;          // the player's cool-down
  bool surface = true;         // at the surface since the last surfacing

  // Every field by name, for checkpoints (minatar_archive.hpp).
  template <typename Archive>
  void archive(Archive& ar) {
    ar("sub_x", sub_x)("sub_y", sub_y)("sub_right", sub_right);
    ar("oxygen", oxygen)("diver_count", diver_count);
    ar("friendly_bullets", friendly_bullets)("enemy_bullets", enemy_bullets);
    ar("fish", fish)("subs", subs)("divers", divers);
    ar("enemy_spawn_speed", enemy_spawn_speed)("enemy_spawn_timer", enemy_spawn_timer);
    ar("diver_spawn_timer", diver_spawn_timer)("move_speed", move_speed);
    ar("ramp_index", ramp_index)("shot_timer", shot_timer)("surface", surface);
  }
};

class Seaquest : public MinAtarEnv {
 public:
  explicit Seaquest(const MinAtarOptions& opt = {});

  // The game's internals, for crafted tests; set_game_state checks every field's range.
  const SeaquestState& game_state() const { return s_; }
  void set_game_state(const SeaquestState& s);

 protected:
  void game_reset() override;
  double game_step(int full_action, bool& terminal) override;
  void game_observe(std::span<float> obs) const override;
  void archive_game(Archive& ar) override;

 private:
  void spawn_enemy();
  void spawn_diver();
  double surface();
  bool on_player(const SeaquestEntity& e) const { return e.x == s_.sub_x && e.y == s_.sub_y; }

  SeaquestState s_;
};

}  // namespace orthorl::envs
