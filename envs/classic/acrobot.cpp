// Acrobot-v1 after Gymnasium 1.4 gymnasium/envs/classic_control/acrobot.py (REFERENCES.md 3.2).
// Compiled with -ffp-contract=off: every expression below keeps Gymnasium's operation order.
#include "envs/classic/acrobot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "envs/classic/classic_checkpoint.hpp"

namespace orthorl::envs {

namespace {
constexpr double kPi = 3.141592653589793;
constexpr double kDt = 0.2;
constexpr double kLinkLength1 = 1.0;
constexpr double kLinkMass1 = 1.0;
constexpr double kLinkMass2 = 1.0;
constexpr double kLinkComPos1 = 0.5;
constexpr double kLinkComPos2 = 0.5;
constexpr double kLinkMoi = 1.0;  // moments of inertia of both links
constexpr double kMaxVel1 = 4 * kPi;
constexpr double kMaxVel2 = 9 * kPi;
constexpr double kAvailTorque[3] = {-1.0, 0.0, +1.0};
constexpr double kGravity = 9.8;
constexpr double kResetBound = 0.1;
constexpr double kWrapLimit = 1e6;  // |angle| beyond which wrapping by 2 pi steps is refused
constexpr const char* kStateNames[4] = {"theta1", "theta2", "dtheta1", "dtheta2"};

using State = std::array<double, 4>;

// The time derivative of (theta1, theta2, dtheta1, dtheta2) under torque a ("book" dynamics).
// Gymnasium augments the state with the torque as a fifth component of derivative 0; it stays
// exactly a through the RK4 stages, so it is passed as a constant here.
State dsdt(const State& s, double a) {
  constexpr double m1 = kLinkMass1, m2 = kLinkMass2, l1 = kLinkLength1;
  constexpr double lc1 = kLinkComPos1, lc2 = kLinkComPos2, I1 = kLinkMoi, I2 = kLinkMoi;
  constexpr double g = kGravity;
  const double theta1 = s[0], theta2 = s[1], dtheta1 = s[2], dtheta2 = s[3];
  const double d1 =
      m1 * (lc1 * lc1) + m2 * ((l1 * l1) + (lc2 * lc2) + 2 * l1 * lc2 * std::cos(theta2)) + I1 + I2;
  const double d2 = m2 * ((lc2 * lc2) + l1 * lc2 * std::cos(theta2)) + I2;
  const double phi2 = m2 * lc2 * g * std::cos(theta1 + theta2 - kPi / 2.0);
  const double phi1 = -m2 * l1 * lc2 * (dtheta2 * dtheta2) * std::sin(theta2) -
                      2 * m2 * l1 * lc2 * dtheta2 * dtheta1 * std::sin(theta2) +
                      (m1 * lc1 + m2 * l1) * g * std::cos(theta1 - kPi / 2) + phi2;
  const double ddtheta2 =
      (a + d2 / d1 * phi1 - m2 * l1 * lc2 * (dtheta1 * dtheta1) * std::sin(theta2) - phi2) /
      (m2 * (lc2 * lc2) + I2 - (d2 * d2) / d1);
  const double ddtheta1 = -(d2 * ddtheta2 + phi1) / d1;
  return {dtheta1, dtheta2, ddtheta1, ddtheta2};
}

// y + h k, elementwise.
State axpy(const State& y, double h, const State& k) {
  return {y[0] + h * k[0], y[1] + h * k[1], y[2] + h * k[2], y[3] + h * k[3]};
}

// Gymnasium's wrap(): shift by the period until x lies in [m, M].
double wrap(double x, double m, double M) {
  const double diff = M - m;
  while (x > M) x = x - diff;
  while (x < m) x = x + diff;
  return x;
}

// Observation buffers are checked before anything changes.
void check_obs_size(std::span<float> obs) {
  if (obs.size() != 6)
    throw std::invalid_argument("Acrobot-v1: observation buffer has " + std::to_string(obs.size()) +
                                " elements, expected 6");
}
}  // namespace

Acrobot::Acrobot() {
  // Box bounds are Gymnasium's float32 array.
  const double v1 = float(kMaxVel1), v2 = float(kMaxVel2);
  obs_space_ = Space::box({6}, {-1, -1, -1, -1, -v1, -v2}, {1, 1, 1, 1, v1, v2}, "float32");
  action_space_ = Space::discrete(3);
}

void Acrobot::reset(std::optional<uint64_t> seed, std::span<float> obs) {
  check_obs_size(obs);
  // U(-0.1, 0.1) per variable, rounded to float32 as Gymnasium's astype(np.float32) does.
  if (seed) rng_ = Rng(*seed);
  for (double& v : s_) v = float(rng_.uniform(-kResetBound, kResetBound));
  t_ = 0;
  started_ = true;
  ended_ = false;
  observe(obs);
}

StepResult Acrobot::step(ActionView action, std::span<float> obs) {
  if (!started_) throw std::logic_error("Acrobot-v1: step() before reset()");
  if (ended_) throw std::logic_error("Acrobot-v1: step() after the episode ended; call reset()");
  check_obs_size(obs);
  if (!action.is_discrete())
    throw std::invalid_argument("Acrobot-v1: " + action_space_.refusal(action));
  if (!action_space_.contains(action.index()))
    throw std::invalid_argument("Acrobot-v1: action " + std::to_string(action.index()) +
                                " is outside Discrete(3); accepted: 0 (torque -1), 1 (0), 2 (+1)");
  const double torque = kAvailTorque[action.index()];

  // One RK4 step over [0, dt]: y' = y + dt/6 (k1 + 2 k2 + 2 k3 + k4).
  constexpr double dt = kDt - 0;
  constexpr double dt2 = dt / 2.0;
  const State& y0 = s_;
  const State k1 = dsdt(y0, torque);
  const State k2 = dsdt(axpy(y0, dt2, k1), torque);
  const State k3 = dsdt(axpy(y0, dt2, k2), torque);
  const State k4 = dsdt(axpy(y0, dt, k3), torque);
  State ns;
  for (int i = 0; i < 4; ++i) ns[i] = y0[i] + dt / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);

  // A state set far outside the dynamics' range can diverge: refuse rather than loop or go NaN.
  for (int i = 0; i < 4; ++i)
    if (!std::isfinite(ns[i]) || (i < 2 && std::abs(ns[i]) > kWrapLimit))
      throw std::invalid_argument("Acrobot-v1: the state diverged: " + std::string(kStateNames[i]) +
                                  " = " + std::to_string(ns[i]) +
                                  " after one RK4 step; set a state with |angle| <= 1e6 and "
                                  "moderate velocities");

  // Angles wrapped into [-pi, pi], velocities clamped.
  ns[0] = wrap(ns[0], -kPi, kPi);
  ns[1] = wrap(ns[1], -kPi, kPi);
  ns[2] = std::min(std::max(ns[2], -kMaxVel1), kMaxVel1);
  ns[3] = std::min(std::max(ns[3], -kMaxVel2), kMaxVel2);
  s_ = ns;

  // The tip above the bar ends the episode; -1 per step, 0 on the terminating step.
  StepResult r;
  r.terminated = -std::cos(s_[0]) - std::cos(s_[1] + s_[0]) > 1.0;
  r.reward = r.terminated ? 0.0 : -1.0;
  ++t_;
  r.truncated = t_ >= kMaxEpisodeSteps;
  ended_ = r.done();
  observe(obs);
  return r;
}

void Acrobot::observe(std::span<float> obs) const {
  obs[0] = float(std::cos(s_[0]));
  obs[1] = float(std::sin(s_[0]));
  obs[2] = float(std::cos(s_[1]));
  obs[3] = float(std::sin(s_[1]));
  obs[4] = float(s_[2]);
  obs[5] = float(s_[3]);
}

std::vector<double> Acrobot::state() const { return {s_.begin(), s_.end()}; }

void Acrobot::set_state(std::span<const double> s) {
  // Validate everything before touching the state.
  if (!started_) throw std::logic_error("Acrobot-v1: set_state() before reset()");
  if (s.size() != 4)
    throw std::invalid_argument("Acrobot-v1: state has " + std::to_string(s.size()) +
                                " values, expected 4 (theta1, theta2, dtheta1, dtheta2)");
  for (int i = 0; i < 4; ++i)
    if (!std::isfinite(s[i]))
      throw std::invalid_argument("Acrobot-v1: state value " + std::string(kStateNames[i]) +
                                  " is " + std::to_string(s[i]) + "; a state must be finite");
  for (int i = 0; i < 4; ++i) s_[i] = s[i];
}

std::string Acrobot::render() const {
  // One line: step count, the four state variables and the tip's height above the pivot.
  const double height = -std::cos(s_[0]) - std::cos(s_[1] + s_[0]);
  char buf[200];
  std::snprintf(buf, sizeof buf,
                "Acrobot-v1 t=%d theta1=%+.4f theta2=%+.4f dtheta1=%+.4f dtheta2=%+.4f "
                "height=%+.4f (goal > 1)%s",
                t_, s_[0], s_[1], s_[2], s_[3], height, ended_ ? " (ended)" : "");
  return buf;
}

void Acrobot::archive(Archive& ar) {
  archive_classic(ar, {id(), kMaxEpisodeSteps, kStateNames, rng_, s_, t_, started_, ended_});
}

}  // namespace orthorl::envs
