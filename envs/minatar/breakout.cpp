// Breakout-MinAtar: a reimplementation of kenjyoung/MinAtar v1.0.15
// minatar/environments/breakout.py from the description in REFERENCES.md section 4.2
// (no ramping; reward +1 per brick; terminal when the ball reaches row 9 uncaught; no time limit).
#include "envs/minatar/breakout.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "envs/minatar/games.hpp"
#include "tensor/archive.hpp"

namespace orthorl::envs {

namespace {

constexpr int kLast = MinAtarEnv::kGrid - 1;  // last row and column index (9)
constexpr int kPaddleRow = kLast;             // the paddle's row
constexpr int kPaddleStart = 4;               // the paddle's column at reset
constexpr int kBallStartY = 3;                // the ball's row at reset
constexpr int kFirstBrickRow = 1;             // bricks fill rows 1..3, every column
constexpr int kLastBrickRow = 3;
constexpr int kChannelPaddle = 0, kChannelBall = 1, kChannelTrail = 2, kChannelBrick = 3;

// Per direction 0..3: the step in x and y, and the direction after each kind of bounce.
constexpr int kDx[4] = {-1, +1, +1, -1};
constexpr int kDy[4] = {-1, -1, +1, +1};
constexpr int kReflectX[4] = {1, 0, 3, 2};  // a side wall flips the x component
constexpr int kReflectY[4] = {3, 2, 1, 0};  // the top wall, a brick, a centred catch flip y
constexpr int kReverse[4] = {2, 3, 0, 1};   // a catch by the paddle's edge flips both

void check_field(const char* field, int value, int lo, int hi) {
  if (value < lo || value > hi)
    throw std::invalid_argument("Breakout-MinAtar: state field " + std::string(field) + " = " +
                                std::to_string(value) + " is outside [" + std::to_string(lo) +
                                ", " + std::to_string(hi) + "]");
}

void fill_bricks(BreakoutState& s) {
  for (int y = kFirstBrickRow; y <= kLastBrickRow; ++y) s.bricks[y].fill(true);
}

bool any_brick(const BreakoutState& s) {
  for (const auto& row : s.bricks)
    for (bool b : row)
      if (b) return true;
  return false;
}

}  // namespace

Breakout::Breakout(const MinAtarOptions& opt)
    : MinAtarEnv("Breakout-MinAtar", 4, {kNoop, kLeft, kRight},
                 {"paddle", "ball", "trail", "brick"}, opt) {}

void Breakout::set_game_state(const BreakoutState& s) {
  check_field("paddle", s.paddle, 0, kLast);
  check_field("ball_x", s.ball_x, 0, kLast);
  check_field("ball_y", s.ball_y, 0, kLast);
  check_field("ball_dir", s.ball_dir, 0, 3);
  check_field("last_x", s.last_x, 0, kLast);
  check_field("last_y", s.last_y, 0, kLast);
  s_ = s;
}

void Breakout::game_reset() {
  // One draw picks the ball's start: the left edge moving down-right, or the right edge
  // moving down-left.
  s_ = BreakoutState{};
  const bool right = rng_.integer(2) == 1;
  s_.ball_x = right ? kLast : 0;
  s_.ball_dir = right ? 3 : 2;
  s_.ball_y = kBallStartY;
  s_.paddle = kPaddleStart;
  fill_bricks(s_);
  s_.strike = false;
  s_.last_x = s_.ball_x;
  s_.last_y = s_.ball_y;
}

double Breakout::game_step(int a, bool& terminal) {
  BreakoutState& s = s_;
  double reward = 0;

  // The paddle moves first, clamped to the grid.
  if (a == kLeft) s.paddle = std::max(0, s.paddle - 1);
  if (a == kRight) s.paddle = std::min(kLast, s.paddle + 1);

  // The ball's candidate cell along its direction; the old cell becomes the trail.
  s.last_x = s.ball_x;
  s.last_y = s.ball_y;
  int nx = s.ball_x + kDx[s.ball_dir];
  int ny = s.ball_y + kDy[s.ball_dir];
  bool touched = false;

  // A side wall: clamp the column and flip the horizontal component.
  if (nx < 0 || nx > kLast) {
    nx = std::clamp(nx, 0, kLast);
    s.ball_dir = kReflectX[s.ball_dir];
  }

  if (ny < 0) {
    // The top wall: stay on row 0 and flip the vertical component.
    ny = 0;
    s.ball_dir = kReflectY[s.ball_dir];
  } else if (s.bricks[ny][nx]) {
    // A brick: only the first touch in a run of consecutive touching steps breaks it and
    // bounces; while `strike` holds the ball passes into the brick's cell untouched.
    touched = true;
    if (!s.strike) {
      reward += 1;
      s.strike = true;
      s.bricks[ny][nx] = false;
      ny = s.last_y;
      s.ball_dir = kReflectY[s.ball_dir];
    }
  } else if (ny == kPaddleRow) {
    // The bottom row: refill an empty wall, then a catch above the paddle bounces straight
    // back, a catch by the paddle's edge reverses the ball, and a miss ends the episode.
    if (!any_brick(s)) fill_bricks(s);
    if (s.ball_x == s.paddle) {
      s.ball_dir = kReflectY[s.ball_dir];
      ny = s.last_y;
    } else if (nx == s.paddle) {
      s.ball_dir = kReverse[s.ball_dir];
      ny = s.last_y;
    } else {
      terminal = true;
    }
  }

  // A step without a brick touch re-arms the strike; then the ball moves.
  if (!touched) s.strike = false;
  s.ball_x = nx;
  s.ball_y = ny;
  return reward;
}

void Breakout::game_observe(std::span<float> obs) const {
  // Ball, paddle, trail, then the brick map.
  obs[cell(s_.ball_y, s_.ball_x, kChannelBall)] = 1;
  obs[cell(kPaddleRow, s_.paddle, kChannelPaddle)] = 1;
  obs[cell(s_.last_y, s_.last_x, kChannelTrail)] = 1;
  for (int y = 0; y < kGrid; ++y)
    for (int x = 0; x < kGrid; ++x)
      if (s_.bricks[y][x]) obs[cell(y, x, kChannelBrick)] = 1;
}

// The state by name; a state read back goes through set_game_state's checks.
void Breakout::archive_game(Archive& ar) { archive_game_state(ar, *this, s_); }

EnvPtr make_breakout(const MinAtarOptions& opt) { return std::make_unique<Breakout>(opt); }

}  // namespace orthorl::envs
