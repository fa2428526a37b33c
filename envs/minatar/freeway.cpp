// Freeway-MinAtar: a reimplementation of kenjyoung/MinAtar v1.0.15
// minatar/environments/freeway.py from the description in REFERENCES.md section 4.3
// (no ramping; +1 per crossing; never terminal by collision; ends on the 2501st step).
#include "envs/minatar/freeway.hpp"

#include <algorithm>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "envs/minatar/games.hpp"
#include "tensor/archive.hpp"

namespace orthorl::envs {

namespace {

constexpr int kLast = MinAtarEnv::kGrid - 1;  // last row and column index (9)
constexpr int kPlayerSpeed = 3;               // steps between chicken moves
constexpr int kTimeLimit = 2500;              // terminate_timer at reset
constexpr int kChickenX = 4;                  // the chicken's fixed column
constexpr int kStartRow = kLast;              // the chicken's row at reset and after a hit
constexpr int kMaxCarSpeed = 5;               // |speed| is drawn from 1..5
constexpr int kChannelChicken = 0, kChannelCar = 1;
constexpr int kChannelSpeed1 = 2;  // speed|s| is channel 1 + |s|

void check_field(const std::string& field, int value, int lo, int hi) {
  if (value < lo || value > hi)
    throw std::invalid_argument("Freeway-MinAtar: state field " + field + " = " +
                                std::to_string(value) + " is outside [" + std::to_string(lo) +
                                ", " + std::to_string(hi) + "]");
}

// x + 1 wraps 9 -> 0 and x - 1 wraps 0 -> 9.
int wrap(int x) { return x < 0 ? kLast : (x > kLast ? 0 : x); }

}  // namespace

Freeway::Freeway(const MinAtarOptions& opt)
    : MinAtarEnv("Freeway-MinAtar", 7, {kNoop, kUp, kDown},
                 {"chicken", "car", "speed1", "speed2", "speed3", "speed4", "speed5"}, opt) {}

void Freeway::set_game_state(const FreewayState& s) {
  check_field("pos", s.pos, 0, kLast);
  check_field("move_timer", s.move_timer, 0, kPlayerSpeed);
  // The step that ends the episode leaves the clock at -1.
  check_field("terminate_timer", s.terminate_timer, -1, kTimeLimit);
  for (int i = 0; i < FreewayState::kCars; ++i) {
    const FreewayCar& c = s.cars[i];
    const std::string car = "cars[" + std::to_string(i) + "].";
    check_field(car + "x", c.x, 0, kLast);
    check_field(car + "y", c.y, 1, kLast - 1);
    check_field(car + "speed", c.speed, -kMaxCarSpeed, kMaxCarSpeed);
    if (c.speed == 0)
      throw std::invalid_argument("Freeway-MinAtar: state field " + car +
                                  "speed = 0; accepted: -5..-1 and 1..5");
    check_field(car + "timer", c.timer, 0, kMaxCarSpeed);
  }
  s_ = s;
}

void Freeway::randomize_cars(bool initialize) {
  // Eight speeds in 1..5 are drawn first, then eight directions (U < 0.5 moves left).
  std::array<int, FreewayState::kCars> speed;
  for (int& v : speed) v = 1 + int(rng_.integer(kMaxCarSpeed));
  for (int& v : speed)
    if (rng_.uniform() < 0.5) v = -v;
  // Every car restarts its timer at |speed|; at reset the cars also go back to column 0.
  for (int i = 0; i < FreewayState::kCars; ++i) {
    FreewayCar& c = s_.cars[i];
    if (initialize) {
      c.x = 0;
      c.y = i + 1;
    }
    c.timer = std::abs(speed[i]);
    c.speed = speed[i];
  }
}

void Freeway::game_reset() {
  // Fresh cars in column 0, the chicken at the bottom, both timers full.
  randomize_cars(true);
  s_.pos = kStartRow;
  s_.move_timer = kPlayerSpeed;
  s_.terminate_timer = kTimeLimit;
}

double Freeway::game_step(int a, bool& terminal) {
  FreewayState& s = s_;
  double reward = 0;

  // The chicken moves up or down once its move timer has run out.
  if (a == kUp && s.move_timer == 0) {
    s.move_timer = kPlayerSpeed;
    s.pos = std::max(0, s.pos - 1);
  } else if (a == kDown && s.move_timer == 0) {
    s.move_timer = kPlayerSpeed;
    s.pos = std::min(kLast, s.pos + 1);
  }

  // Reaching row 0 scores, re-draws every car's speed and direction (not its position) and
  // sends the chicken back to the bottom.
  if (s.pos == 0) {
    reward += 1;
    randomize_cars(false);
    s.pos = kStartRow;
  }

  // Each car knocks the chicken back if on it, moves when its timer is out (wrapping at the
  // edges, and knocking back again), or else counts its timer down.
  for (FreewayCar& c : s.cars) {
    if (c.x == kChickenX && c.y == s.pos) s.pos = kStartRow;
    if (c.timer == 0) {
      c.timer = std::abs(c.speed);
      c.x = wrap(c.x + (c.speed > 0 ? 1 : -1));
      if (c.x == kChickenX && c.y == s.pos) s.pos = kStartRow;
    } else {
      c.timer -= 1;
    }
  }

  // Timers: the chicken's cool-down, and the episode clock (terminal once below zero).
  s.move_timer -= s.move_timer > 0;
  s.terminate_timer -= 1;
  if (s.terminate_timer < 0) terminal = true;
  return reward;
}

void Freeway::game_observe(std::span<float> obs) const {
  // The chicken, then each car with a trail cell behind it on its speed's channel.
  obs[cell(s_.pos, kChickenX, kChannelChicken)] = 1;
  for (const FreewayCar& c : s_.cars) {
    obs[cell(c.y, c.x, kChannelCar)] = 1;
    const int back_x = wrap(c.speed > 0 ? c.x - 1 : c.x + 1);
    obs[cell(c.y, back_x, kChannelSpeed1 + std::abs(c.speed) - 1)] = 1;
  }
}

// The state by name; a state read back goes through set_game_state's checks.
void Freeway::archive_game(Archive& ar) { archive_game_state(ar, *this, s_); }

EnvPtr make_freeway(const MinAtarOptions& opt) { return std::make_unique<Freeway>(opt); }

}  // namespace orthorl::envs
