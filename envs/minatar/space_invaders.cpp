// SpaceInvaders-MinAtar: a reimplementation of kenjyoung/MinAtar v1.0.15
// minatar/environments/space_invaders.py from the description in REFERENCES.md section 4.5
// (ramping; reward +1 per alien hit; terminal when an alien or an enemy bullet is on the
// cannon, or when the block must step down while an alien is on row 9; no time limit).
#include "envs/minatar/space_invaders.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "envs/minatar/games.hpp"
#include "tensor/archive.hpp"

namespace orthorl::envs {

namespace {

using Map = SpaceInvadersState::Map;

constexpr int kLast = MinAtarEnv::kGrid - 1;    // last row and column index (9)
constexpr int kCannonRow = kLast;               // the cannon's row
constexpr int kCannonStart = 5;                 // the cannon's column at reset
constexpr int kShotCoolDown = 5;                // the cannon's cool-down after a shot
constexpr int kEnemyMoveInterval = 12;          // the block's move period cap at reset
constexpr int kMinMoveInterval = 6;             // ramping stops lowering the cap here
constexpr int kEnemyShotInterval = 10;          // the aliens shoot every 11th step
constexpr int kBlockTop = 0, kBlockBottom = 3;  // a wave fills rows 0..3
constexpr int kBlockLeft = 2, kBlockRight = 7;  // and columns 2..7
constexpr int kChannelCannon = 0, kChannelAlien = 1, kChannelAlienLeft = 2, kChannelAlienRight = 3,
              kChannelFriendlyBullet = 4, kChannelEnemyBullet = 5;

// A crafted state's field outside [lo, hi] is refused, naming it.
void check_field(const char* field, int value, int lo, int hi) {
  if (value < lo || value > hi)
    throw std::invalid_argument("SpaceInvaders-MinAtar: state field " + std::string(field) + " = " +
                                std::to_string(value) + " is outside [" + std::to_string(lo) +
                                ", " + std::to_string(hi) + "]");
}

// A fresh wave: rows 0..3 by columns 2..7.
void fill_wave(Map& aliens) {
  for (int y = kBlockTop; y <= kBlockBottom; ++y)
    for (int x = kBlockLeft; x <= kBlockRight; ++x) aliens[y][x] = true;
}

// Occupied cells of a map.
int count(const Map& m) {
  int n = 0;
  for (const auto& row : m)
    for (bool b : row) n += b;
  return n;
}

// Whether any cell of column x (or row y, below) is occupied.
bool column_occupied(const Map& m, int x) {
  for (const auto& row : m)
    if (row[x]) return true;
  return false;
}

bool row_occupied(const Map& m, int y) {
  for (bool b : m[y])
    if (b) return true;
  return false;
}

// numpy.roll along rows: +1 moves every row down one (row 9 wraps to row 0), -1 moves up.
void roll_rows(Map& m, int shift) {
  if (shift > 0) {
    std::rotate(m.begin(), m.end() - 1, m.end());
  } else {
    std::rotate(m.begin(), m.begin() + 1, m.end());
  }
}

// numpy.roll along columns: +1 moves every cell right one (column 9 wraps to 0), -1 moves left.
void roll_columns(Map& m, int shift) {
  for (auto& row : m) {
    if (shift > 0) {
      std::rotate(row.begin(), row.end() - 1, row.end());
    } else {
      std::rotate(row.begin(), row.begin() + 1, row.end());
    }
  }
}

// The lowest alien of column x, or -1 for an empty column.
int lowest_alien(const Map& aliens, int x) {
  for (int y = kLast; y >= 0; --y)
    if (aliens[y][x]) return y;
  return -1;
}

// The shooter: columns are searched by distance from the cannon, the lower column first on a
// tie (MinAtar's stable sort by |x - pos|), and the first occupied one shoots from its lowest
// alien. Returns false when there is no alien at all.
bool nearest_alien(const Map& aliens, int pos, int& y_out, int& x_out) {
  for (int d = 0; d <= kLast; ++d) {
    for (int x : {pos - d, pos + d}) {
      if (x < 0 || x > kLast) continue;
      const int y = lowest_alien(aliens, x);
      if (y >= 0) {
        y_out = y;
        x_out = x;
        return true;
      }
    }
  }
  return false;
}

}  // namespace

SpaceInvaders::SpaceInvaders(const MinAtarOptions& opt)
    : MinAtarEnv(
          "SpaceInvaders-MinAtar", 6, {kNoop, kLeft, kRight, kFire},
          {"cannon", "alien", "alien_left", "alien_right", "friendly_bullet", "enemy_bullet"},
          opt) {}

void SpaceInvaders::set_game_state(const SpaceInvadersState& s) {
  check_field("pos", s.pos, 0, kLast);
  if (s.alien_dir != -1 && s.alien_dir != 1)
    throw std::invalid_argument("SpaceInvaders-MinAtar: state field alien_dir = " +
                                std::to_string(s.alien_dir) + " must be -1 or +1");
  check_field("move_interval", s.move_interval, kMinMoveInterval, kEnemyMoveInterval);
  check_field("alien_move_timer", s.alien_move_timer, 0, kEnemyMoveInterval);
  check_field("alien_shot_timer", s.alien_shot_timer, 0, kEnemyShotInterval);
  check_field("shot_timer", s.shot_timer, 0, kShotCoolDown);
  check_field("ramp_index", s.ramp_index, 0, kEnemyMoveInterval - kMinMoveInterval);
  // MinAtar refills the block at the end of the step that clears it: a live state has aliens.
  check_field("number of aliens", count(s.aliens), 1, MinAtarEnv::kGrid * MinAtarEnv::kGrid);
  s_ = s;
}

void SpaceInvaders::game_reset() {
  // The cannon in the middle of row 9, a full wave moving left, all timers at their start.
  s_ = SpaceInvadersState{};
  s_.pos = kCannonStart;
  fill_wave(s_.aliens);
  s_.alien_dir = -1;
  s_.move_interval = kEnemyMoveInterval;
  s_.alien_move_timer = s_.move_interval;
  s_.alien_shot_timer = kEnemyShotInterval;
  s_.shot_timer = 0;
  s_.ramp_index = 0;
}

double SpaceInvaders::game_step(int a, bool& terminal) {
  SpaceInvadersState& s = s_;
  double reward = 0;

  // The cannon fires when cooled down (a shot on cool-down does nothing), or moves.
  if (a == kFire && s.shot_timer == 0) {
    s.friendly_bullets[kCannonRow][s.pos] = true;
    s.shot_timer = kShotCoolDown;
  } else if (a == kLeft) {
    s.pos = std::max(0, s.pos - 1);
  } else if (a == kRight) {
    s.pos = std::min(kLast, s.pos + 1);
  }

  // Friendly bullets rise one row; those on row 0 leave (rolled to row 9, which is cleared).
  roll_rows(s.friendly_bullets, -1);
  s.friendly_bullets[kLast].fill(false);

  // Enemy bullets fall one row; those on row 9 leave. One landing on the cannon ends the game.
  roll_rows(s.enemy_bullets, +1);
  s.enemy_bullets[0].fill(false);
  if (s.enemy_bullets[kCannonRow][s.pos]) terminal = true;

  // An alien on the cannon ends the game, before and after the block moves.
  if (s.aliens[kCannonRow][s.pos]) terminal = true;
  if (s.alien_move_timer == 0) {
    // The period shrinks with the number of aliens left; at an edge the block turns and
    // steps down (an alien already on row 9 ends the game), otherwise it moves sideways.
    s.alien_move_timer = std::min(count(s.aliens), s.move_interval);
    const bool at_edge = (s.alien_dir < 0 && column_occupied(s.aliens, 0)) ||
                         (s.alien_dir > 0 && column_occupied(s.aliens, kLast));
    if (at_edge) {
      s.alien_dir = -s.alien_dir;
      if (row_occupied(s.aliens, kLast)) terminal = true;
      roll_rows(s.aliens, +1);
    } else {
      roll_columns(s.aliens, s.alien_dir);
    }
    if (s.aliens[kCannonRow][s.pos]) terminal = true;
  }

  // The alien nearest the cannon drops a bullet in its own cell.
  if (s.alien_shot_timer == 0) {
    s.alien_shot_timer = kEnemyShotInterval;
    int y = 0, x = 0;
    if (nearest_alien(s.aliens, s.pos, y, x)) s.enemy_bullets[y][x] = true;
  }

  // Every cell holding an alien and a friendly bullet scores +1 and clears both.
  for (int y = 0; y < kGrid; ++y) {
    for (int x = 0; x < kGrid; ++x) {
      if (s.aliens[y][x] && s.friendly_bullets[y][x]) {
        reward += 1;
        s.aliens[y][x] = false;
        s.friendly_bullets[y][x] = false;
      }
    }
  }

  // Timers; a cleared wave respawns (direction kept), one step faster when ramping.
  s.shot_timer -= s.shot_timer > 0;
  --s.alien_move_timer;
  --s.alien_shot_timer;
  if (count(s.aliens) == 0) {
    if (s.move_interval > kMinMoveInterval && ramping_) {
      --s.move_interval;
      ++s.ramp_index;
    }
    fill_wave(s.aliens);
  }
  return reward;
}

void SpaceInvaders::game_observe(std::span<float> obs) const {
  // The cannon, each alien with its direction channel, then both bullet maps.
  obs[cell(kCannonRow, s_.pos, kChannelCannon)] = 1;
  const int dir_channel = s_.alien_dir < 0 ? kChannelAlienLeft : kChannelAlienRight;
  for (int y = 0; y < kGrid; ++y) {
    for (int x = 0; x < kGrid; ++x) {
      if (s_.aliens[y][x]) {
        obs[cell(y, x, kChannelAlien)] = 1;
        obs[cell(y, x, dir_channel)] = 1;
      }
      if (s_.friendly_bullets[y][x]) obs[cell(y, x, kChannelFriendlyBullet)] = 1;
      if (s_.enemy_bullets[y][x]) obs[cell(y, x, kChannelEnemyBullet)] = 1;
    }
  }
}

// The state by name; a state read back goes through set_game_state's checks.
void SpaceInvaders::archive_game(Archive& ar) { archive_game_state(ar, *this, s_); }

EnvPtr make_space_invaders(const MinAtarOptions& opt) {
  return std::make_unique<SpaceInvaders>(opt);
}

}  // namespace orthorl::envs
