// Pendulum-v1 after Gymnasium 1.x gymnasium/envs/classic_control/pendulum.py, reimplemented from
// its documented dynamics. Compiled with -ffp-contract=off: every expression below keeps
// Gymnasium's operation order and NumPy's types (float64 state, float32 torque).
#include "envs/classic/pendulum.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "envs/classic/classic_checkpoint.hpp"

namespace orthorl::envs {

namespace {
constexpr double kPi = 3.141592653589793;
constexpr double kGravity = 10.0;
constexpr double kMass = 1.0;
constexpr double kLength = 1.0;
constexpr double kDt = 0.05;  // seconds per step
constexpr double kMaxSpeed = 8.0;
constexpr float kMaxTorque = 2.0f;
constexpr double kGravityGain = 3 * kGravity / (2 * kLength);  // 3 g / (2 l), Python's order
constexpr float kTorqueGain = float(3.0 / (kMass * kLength * kLength));  // 3 / (m l^2)
constexpr double kSpeedCost = 0.1;
constexpr float kTorqueCost = 0.001f;  // NumPy rounds the factor to float32 for a float32 torque
constexpr double kResetAngle = kPi;    // theta ~ U(-pi, pi)
constexpr double kResetSpeed = 1.0;    // theta_dot ~ U(-1, 1)
constexpr const char* kStateNames[2] = {"theta", "theta_dot"};

// ((x + pi) mod 2 pi) - pi, with NumPy's floored mod: the remainder takes the divisor's sign.
double angle_normalize(double x) {
  constexpr double kTwoPi = 2 * kPi;
  double mod = std::fmod(x + kPi, kTwoPi);
  if (mod != 0) {
    if (mod < 0) mod += kTwoPi;
  } else {
    mod = std::copysign(0.0, kTwoPi);
  }
  return mod - kPi;
}

// Observation buffers are checked before anything changes.
void check_obs_size(std::span<float> obs) {
  if (obs.size() != 3)
    throw std::invalid_argument("Pendulum-v1: observation buffer has " +
                                std::to_string(obs.size()) + " elements, expected 3");
}
}  // namespace

Pendulum::Pendulum() {
  obs_space_ = Space::box({3}, {-1, -1, -kMaxSpeed}, {1, 1, kMaxSpeed}, "float32");
  action_space_ = Space::box({1}, {-kMaxTorque}, {kMaxTorque}, "float32");
}

void Pendulum::reset(std::optional<uint64_t> seed, std::span<float> obs) {
  check_obs_size(obs);
  if (seed) rng_ = Rng(*seed);
  s_[0] = rng_.uniform(-kResetAngle, kResetAngle);
  s_[1] = rng_.uniform(-kResetSpeed, kResetSpeed);
  t_ = 0;
  started_ = true;
  ended_ = false;
  observe(obs);
}

StepResult Pendulum::step(ActionView action, std::span<float> obs) {
  if (!started_) throw std::logic_error("Pendulum-v1: step() before reset()");
  if (ended_) throw std::logic_error("Pendulum-v1: step() after the episode ended; call reset()");
  check_obs_size(obs);
  // One finite torque, clipped into [-2, 2] (bounds are not refused: see pendulum.hpp).
  if (const std::string why = action_space_.refusal(action, /*check_bounds=*/false); !why.empty())
    throw std::invalid_argument("Pendulum-v1: " + why);
  const float u = std::clamp(action.values()[0], -kMaxTorque, kMaxTorque);
  const double th = s_[0], thdot = s_[1];

  // The cost of the state before the step; the torque's term in float32.
  const double upright = angle_normalize(th);
  const float torque_cost = kTorqueCost * (u * u);
  const double cost = upright * upright + kSpeedCost * (thdot * thdot) + double(torque_cost);

  // Semi-implicit Euler: the speed first (clipped), then the angle with the new speed.
  const float torque_acc = kTorqueGain * u;
  double newthdot = thdot + (kGravityGain * std::sin(th) + double(torque_acc)) * kDt;
  newthdot = std::clamp(newthdot, -kMaxSpeed, kMaxSpeed);
  const double newth = th + newthdot * kDt;
  s_[0] = newth;
  s_[1] = newthdot;

  // Never terminated; truncated by the time limit.
  StepResult r;
  r.reward = -cost;
  ++t_;
  r.truncated = t_ >= kMaxEpisodeSteps;
  ended_ = r.done();
  observe(obs);
  return r;
}

void Pendulum::observe(std::span<float> obs) const {
  obs[0] = float(std::cos(s_[0]));
  obs[1] = float(std::sin(s_[0]));
  obs[2] = float(s_[1]);
}

std::vector<double> Pendulum::state() const { return {s_.begin(), s_.end()}; }

void Pendulum::set_state(std::span<const double> s) {
  // Validate everything before touching the state.
  if (!started_) throw std::logic_error("Pendulum-v1: set_state() before reset()");
  if (s.size() != 2)
    throw std::invalid_argument("Pendulum-v1: state has " + std::to_string(s.size()) +
                                " values, expected 2 (theta, theta_dot)");
  for (int i = 0; i < 2; ++i)
    if (!std::isfinite(s[i]))
      throw std::invalid_argument("Pendulum-v1: state value " + std::string(kStateNames[i]) +
                                  " is " + std::to_string(s[i]) + "; a state must be finite");
  for (int i = 0; i < 2; ++i) s_[i] = s[i];
}

std::string Pendulum::render() const {
  // One line: step count, the state and the angle from upright in [-pi, pi).
  char buf[160];
  std::snprintf(buf, sizeof buf, "Pendulum-v1 t=%d theta=%+.4f theta_dot=%+.4f (upright %+.4f)%s",
                t_, s_[0], s_[1], angle_normalize(s_[0]), ended_ ? " (ended)" : "");
  return buf;
}

void Pendulum::archive(Archive& ar) {
  archive_classic(ar, {id(), kMaxEpisodeSteps, kStateNames, rng_, s_, t_, started_, ended_});
}

}  // namespace orthorl::envs
