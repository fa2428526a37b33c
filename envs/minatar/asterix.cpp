// Asterix-MinAtar: a reimplementation of kenjyoung/MinAtar v1.0.15
// minatar/environments/asterix.py from the description in REFERENCES.md section 4.4
// (ramping; +1 per gold; terminal on touching an enemy; no time limit).
#include "envs/minatar/asterix.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "envs/minatar/games.hpp"
#include "tensor/archive.hpp"

namespace orthorl::envs {

namespace {

constexpr int kLast = MinAtarEnv::kGrid - 1;  // last row and column index (9)
constexpr int kRampInterval = 100;            // steps between difficulty ramps
constexpr int kInitSpawnSpeed = 10;           // steps between spawns at reset
constexpr int kInitMoveInterval = 5;          // steps between entity moves at reset
constexpr int kPlayerStartX = 5, kPlayerStartY = 5;
constexpr int kPlayerMinY = 1, kPlayerMaxY = 8;  // the player stays on the entity rows
constexpr double kGoldProb = 1.0 / 3.0;          // a spawned entity is gold with this chance
constexpr int kChannelPlayer = 0, kChannelEnemy = 1, kChannelTrail = 2, kChannelGold = 3;

void check_field(const std::string& field, int value, int lo, int hi) {
  if (value < lo || value > hi)
    throw std::invalid_argument("Asterix-MinAtar: state field " + field + " = " +
                                std::to_string(value) + " is outside [" + std::to_string(lo) +
                                ", " + std::to_string(hi) + "]");
}

}  // namespace

Asterix::Asterix(const MinAtarOptions& opt)
    : MinAtarEnv("Asterix-MinAtar", 4, {kNoop, kLeft, kUp, kRight, kDown},
                 {"player", "enemy", "trail", "gold"}, opt) {}

void Asterix::set_game_state(const AsterixState& s) {
  check_field("player_x", s.player_x, 0, kLast);
  check_field("player_y", s.player_y, kPlayerMinY, kPlayerMaxY);
  for (int i = 0; i < AsterixState::kSlots; ++i)
    check_field("entities[" + std::to_string(i) + "].x", s.entities[i].x, 0, kLast);
  check_field("spawn_speed", s.spawn_speed, 1, kInitSpawnSpeed);
  check_field("spawn_timer", s.spawn_timer, 0, kInitSpawnSpeed);
  check_field("move_speed", s.move_speed, 1, kInitMoveInterval);
  check_field("move_timer", s.move_timer, 0, kInitMoveInterval);
  check_field("ramp_timer", s.ramp_timer, -1, kRampInterval);
  check_field("ramp_index", s.ramp_index, 0, 1 << 30);
  s_ = s;
}

void Asterix::game_reset() {
  // The player in the middle, no entities, every timer full.
  s_ = AsterixState{};
  s_.player_x = kPlayerStartX;
  s_.player_y = kPlayerStartY;
  s_.spawn_speed = s_.spawn_timer = kInitSpawnSpeed;
  s_.move_speed = s_.move_timer = kInitMoveInterval;
  s_.ramp_timer = kRampInterval;
  s_.ramp_index = 0;
}

void Asterix::spawn_entity() {
  // Two uniforms (side, kind) are drawn even when every slot is taken; then a free slot is
  // chosen uniformly among the free ones in slot order.
  const bool lr = rng_.uniform() < 0.5;
  const bool gold = rng_.uniform() < kGoldProb;
  std::array<int, AsterixState::kSlots> free{};
  int n_free = 0;
  for (int i = 0; i < AsterixState::kSlots; ++i)
    if (!s_.entities[i].alive) free[n_free++] = i;
  if (n_free == 0) return;
  const int slot = free[rng_.integer(uint64_t(n_free))];
  s_.entities[slot] = AsterixEntity{true, lr ? 0 : kLast, lr, gold};
}

double Asterix::game_step(int a, bool& terminal) {
  AsterixState& s = s_;
  double reward = 0;

  // Contact with slot i's entity: gold scores and vanishes, an enemy ends the episode (the
  // rest of the step still runs, as in MinAtar).
  auto touch = [&](int i) {
    AsterixEntity& e = s.entities[i];
    if (!e.alive || e.x != s.player_x || i + 1 != s.player_y) return;
    if (e.gold) {
      e.alive = false;
      reward += 1;
    } else {
      terminal = true;
    }
  };

  // Spawn when the spawn timer has run out.
  if (s.spawn_timer == 0) {
    spawn_entity();
    s.spawn_timer = s.spawn_speed;
  }

  // The player moves, columns 0..9 and rows 1..8; then contacts are resolved.
  if (a == kLeft) s.player_x = std::max(0, s.player_x - 1);
  if (a == kRight) s.player_x = std::min(kLast, s.player_x + 1);
  if (a == kUp) s.player_y = std::max(kPlayerMinY, s.player_y - 1);
  if (a == kDown) s.player_y = std::min(kPlayerMaxY, s.player_y + 1);
  for (int i = 0; i < AsterixState::kSlots; ++i) touch(i);

  // When the move timer has run out every entity steps along its row, leaves past the edge,
  // and contacts are resolved again.
  if (s.move_timer == 0) {
    s.move_timer = s.move_speed;
    for (int i = 0; i < AsterixState::kSlots; ++i) {
      AsterixEntity& e = s.entities[i];
      if (!e.alive) continue;
      e.x += e.lr ? 1 : -1;
      if (e.x < 0 || e.x > kLast) {
        e = AsterixEntity{};
        continue;
      }
      touch(i);
    }
  }

  // Both timers count down every step.
  s.spawn_timer -= 1;
  s.move_timer -= 1;

  // Ramping: after the ramp timer has run below zero, spawns get faster, and moves get faster
  // on every other ramp; it stops once both periods are 1.
  if (ramping_ && (s.spawn_speed > 1 || s.move_speed > 1)) {
    if (s.ramp_timer >= 0) {
      s.ramp_timer -= 1;
    } else {
      if (s.move_speed > 1 && s.ramp_index % 2 == 1) s.move_speed -= 1;
      if (s.spawn_speed > 1) s.spawn_speed -= 1;
      s.ramp_index += 1;
      s.ramp_timer = kRampInterval;
    }
  }
  return reward;
}

void Asterix::game_observe(std::span<float> obs) const {
  // The player, then each entity on its kind's channel with a trail cell behind it.
  obs[cell(s_.player_y, s_.player_x, kChannelPlayer)] = 1;
  for (int i = 0; i < AsterixState::kSlots; ++i) {
    const AsterixEntity& e = s_.entities[i];
    if (!e.alive) continue;
    const int y = i + 1;
    obs[cell(y, e.x, e.gold ? kChannelGold : kChannelEnemy)] = 1;
    const int back_x = e.lr ? e.x - 1 : e.x + 1;
    if (back_x >= 0 && back_x <= kLast) obs[cell(y, back_x, kChannelTrail)] = 1;
  }
}

// The state by name; a state read back goes through set_game_state's checks.
void Asterix::archive_game(Archive& ar) { archive_game_state(ar, *this, s_); }

EnvPtr make_asterix(const MinAtarOptions& opt) { return std::make_unique<Asterix>(opt); }

}  // namespace orthorl::envs
