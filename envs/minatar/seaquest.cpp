// Seaquest-MinAtar: a reimplementation of kenjyoung/MinAtar v1.0.15
// minatar/environments/seaquest.py from the description in REFERENCES.md section 4.6
// (ramping; +1 per enemy shot, oxygen * 10 // 200 for surfacing with six divers; terminal on a
// fish, sub or enemy bullet on the player, on running out of oxygen, or on surfacing with no
// diver; no time limit). Quirks kept: a full rescue leaves diver_count = -1; an enemy sub
// removed during its update still takes its shot; the spawn draws are made before a spawn is
// skipped; the episode ends on the step after the one where oxygen reaches 0 (seaquest.py tests
// oxygen < 0 before the step's decrement; REFERENCES.md's "oxygen <= 0" would end it one step
// early), and the gauge of a negative oxygen follows numpy's slice (all but the last cell).
#include "envs/minatar/seaquest.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

#include "envs/minatar/games.hpp"
#include "tensor/archive.hpp"

namespace orthorl::envs {

namespace {

constexpr int kLast = MinAtarEnv::kGrid - 1;       // last row and column index (9)
constexpr int kMaxOxygen = 200;                    // a full tank
constexpr int kInitSpawnSpeed = 20;                // the enemy spawn period at reset
constexpr int kDiverSpawnSpeed = 30;               // the diver spawn period
constexpr int kInitMoveInterval = 5;               // the enemies' move timer reload at reset
constexpr int kMinMoveInterval = 2;                // ramping stops lowering it here
constexpr int kShotCoolDown = 5;                   // the player's cool-down after a shot
constexpr int kEnemyShotInterval = 10;             // an enemy sub shoots every 11th step
constexpr int kDiverMoveInterval = 5;              // a diver moves every 6th step
constexpr int kMaxDiverCount = 6;                  // divers the sub can carry
constexpr int kStartX = 5;                         // the sub's column at reset
constexpr int kLowestSubRow = 8;                   // the sub cannot enter the gauge row
constexpr int kGaugeRow = kLast;                   // the oxygen and diver gauges' row
constexpr int kFirstSpawnRow = 1, kSpawnRows = 8;  // enemies and divers appear in rows 1..8
constexpr int kChannelSubFront = 0, kChannelSubBack = 1, kChannelFriendlyBullet = 2,
              kChannelTrail = 3, kChannelEnemyBullet = 4, kChannelFish = 5, kChannelSub = 6,
              kChannelOxygen = 7, kChannelDivers = 8, kChannelDiver = 9;

// Python's floor division, for the gauge and reward of a negative oxygen.
int floor_div(int a, int b) { return a / b - (a % b != 0 && (a < 0) != (b < 0)); }

// An x outside the grid, and the x step of an entity's heading.
bool off_grid(int x) { return x < 0 || x > kLast; }
int step_x(const SeaquestEntity& e) { return e.right ? 1 : -1; }

// The first entry of a list at cell (x, y), or -1.
template <int N>
int find_at(const SeaquestList<N>& list, int x, int y) {
  for (int i = 0; i < list.size; ++i)
    if (list[i].x == x && list[i].y == y) return i;
  return -1;
}

// A crafted state's field outside [lo, hi] is refused, naming it.
void check_field(const char* field, int value, int lo, int hi) {
  if (value < lo || value > hi)
    throw std::invalid_argument("Seaquest-MinAtar: state field " + std::string(field) + " = " +
                                std::to_string(value) + " is outside [" + std::to_string(lo) +
                                ", " + std::to_string(hi) + "]");
}

// Every entity of a list on the grid, with the timers its kind uses (a maximum of 0 means
// unused, not checked) within their periods.
template <int N>
void check_list(const char* name, const SeaquestList<N>& list, int lo_y, int hi_y,
                int max_move_timer, int max_shot_timer) {
  check_field((std::string(name) + " count").c_str(), list.size, 0, N);
  for (int i = 0; i < list.size; ++i) {
    const std::string at = std::string(name) + "[" + std::to_string(i) + "].";
    check_field((at + "x").c_str(), list[i].x, 0, kLast);
    check_field((at + "y").c_str(), list[i].y, lo_y, hi_y);
    if (max_move_timer > 0)
      check_field((at + "move_timer").c_str(), list[i].move_timer, 0, max_move_timer);
    if (max_shot_timer > 0)
      check_field((at + "shot_timer").c_str(), list[i].shot_timer, 0, max_shot_timer);
  }
}

}  // namespace

Seaquest::Seaquest(const MinAtarOptions& opt)
    : MinAtarEnv("Seaquest-MinAtar", 10, {kNoop, kLeft, kUp, kRight, kDown, kFire},
                 {"sub_front", "sub_back", "friendly_bullet", "trail", "enemy_bullet", "enemy_fish",
                  "enemy_sub", "oxygen_guage", "diver_guage", "diver"},
                 opt) {}

void Seaquest::set_game_state(const SeaquestState& s) {
  check_field("sub_x", s.sub_x, 0, kLast);
  check_field("sub_y", s.sub_y, 0, kLowestSubRow);
  // Facing a way takes a step that way, so the back cell (behind the front) is on the grid.
  if (s.sub_x == (s.sub_right ? 0 : kLast))
    throw std::invalid_argument("Seaquest-MinAtar: a sub facing " +
                                std::string(s.sub_right ? "right" : "left") +
                                " cannot be at "
                                "sub_x = " +
                                std::to_string(s.sub_x) + " (its back cell would be off the grid)");
  // Oxygen reaches -1 on the last breath; the step that then ends the episode under water
  // leaves -2.
  check_field("oxygen", s.oxygen, -2, kMaxOxygen);
  check_field("diver_count", s.diver_count, std::numeric_limits<int>::min(), kMaxDiverCount);
  check_list("friendly_bullets", s.friendly_bullets, 0, kLowestSubRow, 0, 0);
  check_list("enemy_bullets", s.enemy_bullets, kFirstSpawnRow, kSpawnRows, 0, 0);
  check_list("fish", s.fish, kFirstSpawnRow, kSpawnRows, kInitMoveInterval, 0);
  check_list("subs", s.subs, kFirstSpawnRow, kSpawnRows, kInitMoveInterval, kEnemyShotInterval);
  check_list("divers", s.divers, kFirstSpawnRow, kSpawnRows, kDiverMoveInterval, 0);
  check_field("enemy_spawn_speed", s.enemy_spawn_speed, 1, kInitSpawnSpeed);
  check_field("enemy_spawn_timer", s.enemy_spawn_timer, 0, kInitSpawnSpeed);
  check_field("diver_spawn_timer", s.diver_spawn_timer, 0, kDiverSpawnSpeed);
  check_field("move_speed", s.move_speed, kMinMoveInterval, kInitMoveInterval);
  check_field("ramp_index", s.ramp_index, 0, kInitSpawnSpeed);
  check_field("shot_timer", s.shot_timer, 0, kShotCoolDown);
  s_ = s;
}

void Seaquest::game_reset() {
  // The sub at the surface facing left, a full tank, no entities, the timers at their start.
  s_ = SeaquestState{};
  s_.sub_x = kStartX;
  s_.sub_y = 0;
  s_.sub_right = false;
  s_.oxygen = kMaxOxygen;
  s_.diver_count = 0;
  s_.enemy_spawn_speed = kInitSpawnSpeed;
  s_.enemy_spawn_timer = s_.enemy_spawn_speed;
  s_.diver_spawn_timer = kDiverSpawnSpeed;
  s_.move_speed = kInitMoveInterval;
  s_.ramp_index = 0;
  s_.shot_timer = 0;
  s_.surface = true;
}

void Seaquest::spawn_enemy() {
  // Three draws: direction, kind (a sub with probability 1/3) and row 1..8.
  const bool right = rng_.uniform() < 0.5;
  const bool is_sub = rng_.uniform() < 1.0 / 3.0;
  const int x = right ? 0 : kLast;
  const int y = kFirstSpawnRow + int(rng_.integer(kSpawnRows));

  // No spawn into a row where an enemy moves the other way (the draws are made regardless).
  for (int i = 0; i < s_.subs.size; ++i)
    if (s_.subs[i].y == y && s_.subs[i].right != right) return;
  for (int i = 0; i < s_.fish.size; ++i)
    if (s_.fish[i].y == y && s_.fish[i].right != right) return;
  if (is_sub) {
    s_.subs.push({x, y, right, s_.move_speed, kEnemyShotInterval});
  } else {
    s_.fish.push({x, y, right, s_.move_speed, 0});
  }
}

void Seaquest::spawn_diver() {
  // Two draws: direction and row 1..8.
  const bool right = rng_.uniform() < 0.5;
  const int x = right ? 0 : kLast;
  const int y = kFirstSpawnRow + int(rng_.integer(kSpawnRows));
  s_.divers.push({x, y, right, kDiverMoveInterval, 0});
}

double Seaquest::surface() {
  // A full load pays the oxygen bar and empties the sub; either way the tank refills and one
  // diver leaves (so a full rescue ends at -1, as in MinAtar).
  s_.surface = true;
  double reward = 0;
  if (s_.diver_count == kMaxDiverCount) {
    s_.diver_count = 0;
    reward = floor_div(s_.oxygen * 10, kMaxOxygen);
  }
  s_.oxygen = kMaxOxygen;
  s_.diver_count -= 1;

  // Ramping: faster spawns every time, faster enemies every second time.
  if (ramping_ && (s_.enemy_spawn_speed > 1 || s_.move_speed > kMinMoveInterval)) {
    if (s_.move_speed > kMinMoveInterval && s_.ramp_index % 2 == 1) --s_.move_speed;
    if (s_.enemy_spawn_speed > 1) --s_.enemy_spawn_speed;
    ++s_.ramp_index;
  }
  return reward;
}

double Seaquest::game_step(int a, bool& terminal) {
  SeaquestState& s = s_;
  double reward = 0;

  // Spawns whose timers ran out: an enemy, then a diver.
  if (s.enemy_spawn_timer == 0) {
    spawn_enemy();
    s.enemy_spawn_timer = s.enemy_spawn_speed;
  }
  if (s.diver_spawn_timer == 0) {
    spawn_diver();
    s.diver_spawn_timer = kDiverSpawnSpeed;
  }

  // The player fires (when cooled down; a shot on cool-down does nothing) or moves.
  if (a == kFire && s.shot_timer == 0) {
    s.friendly_bullets.push({s.sub_x, s.sub_y, s.sub_right, 0, 0});
    s.shot_timer = kShotCoolDown;
  } else if (a == kLeft) {
    s.sub_x = std::max(0, s.sub_x - 1);
    s.sub_right = false;
  } else if (a == kRight) {
    s.sub_x = std::min(kLast, s.sub_x + 1);
    s.sub_right = true;
  } else if (a == kUp) {
    s.sub_y = std::max(0, s.sub_y - 1);
  } else if (a == kDown) {
    s.sub_y = std::min(kLowestSubRow, s.sub_y + 1);
  }

  // Friendly bullets, newest first: fly one cell, leave the grid, or hit the first fish (else
  // the first sub) in their cell, removing both for +1.
  for (int i = s.friendly_bullets.size - 1; i >= 0; --i) {
    SeaquestEntity& b = s.friendly_bullets[i];
    b.x += step_x(b);
    if (off_grid(b.x)) {
      s.friendly_bullets.erase(i);
      continue;
    }
    if (const int f = find_at(s.fish, b.x, b.y); f >= 0) {
      s.fish.erase(f);
      s.friendly_bullets.erase(i);
      reward += 1;
    } else if (const int e = find_at(s.subs, b.x, b.y); e >= 0) {
      s.subs.erase(e);
      s.friendly_bullets.erase(i);
      reward += 1;
    }
  }

  // Divers, newest first: one on the sub boards it if there is room; otherwise it moves on
  // its timer, leaves the grid, or boards after moving onto the sub.
  for (int i = s.divers.size - 1; i >= 0; --i) {
    SeaquestEntity& d = s.divers[i];
    if (on_player(d) && s.diver_count < kMaxDiverCount) {
      s.divers.erase(i);
      ++s.diver_count;
    } else if (d.move_timer == 0) {
      d.move_timer = kDiverMoveInterval;
      d.x += step_x(d);
      if (off_grid(d.x)) {
        s.divers.erase(i);
      } else if (on_player(d) && s.diver_count < kMaxDiverCount) {
        s.divers.erase(i);
        ++s.diver_count;
      }
    } else {
      --d.move_timer;
    }
  }

  // Enemy subs, newest first: touching the player ends the game; on its timer a sub moves,
  // leaves the grid, reaches the player, or meets the first friendly bullet in its cell
  // (both removed, +1). Its shot comes after, even from a sub removed this step.
  for (int i = s.subs.size - 1; i >= 0; --i) {
    SeaquestEntity sub = s.subs[i];
    bool removed = false;
    if (on_player(sub)) terminal = true;
    if (sub.move_timer == 0) {
      sub.move_timer = s.move_speed;
      sub.x += step_x(sub);
      if (off_grid(sub.x)) {
        removed = true;
      } else if (on_player(sub)) {
        terminal = true;
      } else if (const int b = find_at(s.friendly_bullets, sub.x, sub.y); b >= 0) {
        s.friendly_bullets.erase(b);
        removed = true;
        reward += 1;
      }
    } else {
      --sub.move_timer;
    }
    if (sub.shot_timer == 0) {
      sub.shot_timer = kEnemyShotInterval;
      s.enemy_bullets.push({sub.x, sub.y, sub.right, 0, 0});
    } else {
      --sub.shot_timer;
    }
    if (removed) {
      s.subs.erase(i);
    } else {
      s.subs[i] = sub;
    }
  }

  // Enemy bullets, newest first: on the player before or after flying one cell ends the game.
  for (int i = s.enemy_bullets.size - 1; i >= 0; --i) {
    SeaquestEntity& b = s.enemy_bullets[i];
    if (on_player(b)) terminal = true;
    b.x += step_x(b);
    if (off_grid(b.x)) {
      s.enemy_bullets.erase(i);
    } else if (on_player(b)) {
      terminal = true;
    }
  }

  // Fish, newest first: as enemy subs, without shooting.
  for (int i = s.fish.size - 1; i >= 0; --i) {
    SeaquestEntity& f = s.fish[i];
    if (on_player(f)) terminal = true;
    if (f.move_timer == 0) {
      f.move_timer = s.move_speed;
      f.x += step_x(f);
      if (off_grid(f.x)) {
        s.fish.erase(i);
      } else if (on_player(f)) {
        terminal = true;
      } else if (const int b = find_at(s.friendly_bullets, f.x, f.y); b >= 0) {
        s.friendly_bullets.erase(b);
        s.fish.erase(i);
        reward += 1;
      }
    } else {
      --f.move_timer;
    }
  }

  // Timers, then oxygen: empty before this step's breath ends the game; under water costs one
  // unit; arriving at the surface with no diver ends the game, with divers it surfaces.
  s.enemy_spawn_timer -= s.enemy_spawn_timer > 0;
  s.diver_spawn_timer -= s.diver_spawn_timer > 0;
  s.shot_timer -= s.shot_timer > 0;
  if (s.oxygen < 0) terminal = true;
  if (s.sub_y > 0) {
    --s.oxygen;
    s.surface = false;
  } else if (!s.surface) {
    if (s.diver_count == 0) {
      terminal = true;
    } else {
      reward += surface();
    }
  }
  return reward;
}

void Seaquest::game_observe(std::span<float> obs) const {
  // The sub: front cell and the back cell behind it.
  obs[cell(s_.sub_y, s_.sub_x, kChannelSubFront)] = 1;
  const int back_x = s_.sub_right ? s_.sub_x - 1 : s_.sub_x + 1;
  obs[cell(s_.sub_y, back_x, kChannelSubBack)] = 1;

  // Gauges on row 9: oxygen over columns [0, oxygen * 10 // 200) with numpy's reading of a
  // negative end (counted from the right), divers over columns [9 - count, 9).
  int oxygen_end = floor_div(s_.oxygen * 10, kMaxOxygen);
  if (oxygen_end < 0) oxygen_end = std::max(0, oxygen_end + kGrid);
  for (int x = 0; x < std::min(oxygen_end, kGrid); ++x) obs[cell(kGaugeRow, x, kChannelOxygen)] = 1;
  for (int x = std::max(0, kLast - s_.diver_count); x < kLast; ++x)
    obs[cell(kGaugeRow, x, kChannelDivers)] = 1;

  // Bullets; then fish, subs and divers, each with a trail cell behind it when on the grid.
  for (int i = 0; i < s_.friendly_bullets.size; ++i) {
    const SeaquestEntity& b = s_.friendly_bullets[i];
    obs[cell(b.y, b.x, kChannelFriendlyBullet)] = 1;
  }
  for (int i = 0; i < s_.enemy_bullets.size; ++i) {
    const SeaquestEntity& b = s_.enemy_bullets[i];
    obs[cell(b.y, b.x, kChannelEnemyBullet)] = 1;
  }
  const auto draw = [&](const SeaquestEntity& e, int channel) {
    obs[cell(e.y, e.x, channel)] = 1;
    const int trail_x = e.x - step_x(e);
    if (!off_grid(trail_x)) obs[cell(e.y, trail_x, kChannelTrail)] = 1;
  };
  for (int i = 0; i < s_.fish.size; ++i) draw(s_.fish[i], kChannelFish);
  for (int i = 0; i < s_.subs.size; ++i) draw(s_.subs[i], kChannelSub);
  for (int i = 0; i < s_.divers.size; ++i) draw(s_.divers[i], kChannelDiver);
}

// The state by name; a state read back goes through set_game_state's checks.
void Seaquest::archive_game(Archive& ar) { archive_game_state(ar, *this, s_); }

EnvPtr make_seaquest(const MinAtarOptions& opt) { return std::make_unique<Seaquest>(opt); }

}  // namespace orthorl::envs
