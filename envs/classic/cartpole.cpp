// CartPole-v1 after Gymnasium 1.4 gymnasium/envs/classic_control/cartpole.py (REFERENCES.md 3.1).
// Compiled with -ffp-contract=off: every expression below keeps Gymnasium's operation order.
#include "envs/classic/cartpole.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "envs/classic/classic_checkpoint.hpp"

namespace orthorl::envs {

namespace {
constexpr double kPi = 3.141592653589793;
constexpr double kGravity = 9.8;
constexpr double kMassCart = 1.0;
constexpr double kMassPole = 0.1;
constexpr double kTotalMass = kMassPole + kMassCart;
constexpr double kLength = 0.5;  // half the pole's length
constexpr double kPoleMassLength = kMassPole * kLength;
constexpr double kForceMag = 10.0;
constexpr double kTau = 0.02;  // seconds between state updates
constexpr double kThetaThreshold = 12 * 2 * kPi / 360;
constexpr double kXThreshold = 2.4;
constexpr double kResetBound = 0.05;
constexpr const char* kStateNames[4] = {"x", "x_dot", "theta", "theta_dot"};

// Observation buffers are checked before anything changes; the throw stays off the hot path.
[[noreturn, gnu::cold]] void throw_obs_size(size_t n) {
  throw std::invalid_argument("CartPole-v1: observation buffer has " + std::to_string(n) +
                              " elements, expected 4");
}
void check_obs_size(std::span<float> obs) {
  if (obs.size() != 4) [[unlikely]]
    throw_obs_size(obs.size());
}

// Why a step cannot run: before reset, after the end, a short buffer or an action other than 0
// and 1, in that order. One call off the hot path for all of them, with few arguments, leaves
// the step its registers.
[[noreturn, gnu::cold, gnu::noinline]] void refuse_step(bool started, bool ended, size_t obs_size,
                                                        ActionView action) {
  if (!started) throw std::logic_error("CartPole-v1: step() before reset()");
  if (ended) throw std::logic_error("CartPole-v1: step() after the episode ended; call reset()");
  if (obs_size != 4) throw_obs_size(obs_size);
  if (!action.is_discrete())
    throw std::invalid_argument("CartPole-v1: " + Space::discrete(2).refusal(action));
  throw std::invalid_argument("CartPole-v1: action " + std::to_string(action.index()) +
                              " is outside Discrete(2); accepted: 0 (left), 1 (right)");
}

// A state that overflowed is refused, naming the first non-finite variable.
[[noreturn, gnu::cold]] void throw_diverged(const std::array<double, 4>& s) {
  int i = 0;
  while (i < 3 && std::isfinite(s[i])) ++i;
  throw std::invalid_argument("CartPole-v1: the state diverged: " + std::string(kStateNames[i]) +
                              " = " + std::to_string(s[i]) +
                              " after one Euler step; set a state of moderate magnitude");
}
}  // namespace

CartPole::CartPole() {
  // Box bounds are Gymnasium's float32 array: twice the termination thresholds, inf elsewhere.
  const double inf = std::numeric_limits<double>::infinity();
  const double hx = float(kXThreshold * 2), ht = float(kThetaThreshold * 2);
  obs_space_ = Space::box({4}, {-hx, -inf, -ht, -inf}, {hx, inf, ht, inf}, "float32");
  action_space_ = Space::discrete(2);
}

void CartPole::reset(std::optional<uint64_t> seed, std::span<float> obs) {
  check_obs_size(obs);
  if (seed) rng_ = Rng(*seed);
  for (double& v : s_) v = rng_.uniform(-kResetBound, kResetBound);
  t_ = 0;
  started_ = true;
  ended_ = false;
  observe(obs);
}

StepResult CartPole::step(ActionView action, std::span<float> obs) {
  if (!started_ || ended_ || obs.size() != 4 || !action.is_discrete() ||
      unsigned(action.index()) > 1) [[unlikely]]
    refuse_step(started_, ended_, obs.size(), action);
  auto [x, x_dot, theta, theta_dot] = s_;

  // Accelerations, in Gymnasium's order of operations.
  const double force = action.index() == 1 ? kForceMag : -kForceMag;
  const double costheta = std::cos(theta);
  const double sintheta = std::sin(theta);
  const double temp = (force + kPoleMassLength * (theta_dot * theta_dot) * sintheta) / kTotalMass;
  const double thetaacc = (kGravity * sintheta - costheta * temp) /
                          (kLength * (4.0 / 3.0 - kMassPole * (costheta * costheta) / kTotalMass));
  const double xacc = temp - kPoleMassLength * thetaacc * costheta / kTotalMass;

  // Explicit Euler: positions advance with the old velocities.
  x = x + kTau * x_dot;
  x_dot = x_dot + kTau * xacc;
  theta = theta + kTau * theta_dot;
  theta_dot = theta_dot + kTau * thetaacc;

  // A state set far outside the dynamics' range can overflow: refuse rather than go NaN.
  if (!(std::isfinite(x) && std::isfinite(x_dot) && std::isfinite(theta) &&
        std::isfinite(theta_dot))) [[unlikely]]
    throw_diverged({x, x_dot, theta, theta_dot});
  // One store per variable: the next step's theta then waits only for this step's theta, not
  // for x_dot at the end of the longest chain, and the next step's sin and cos start early.
  s_[0] = x;
  s_[1] = x_dot;
  s_[2] = theta;
  s_[3] = theta_dot;

  // Strict thresholds on the float64 state; +1 on every step, the terminating one included.
  StepResult r;
  r.terminated =
      x < -kXThreshold || x > kXThreshold || theta < -kThetaThreshold || theta > kThetaThreshold;
  r.reward = 1.0;
  ++t_;
  r.truncated = t_ >= kMaxEpisodeSteps;
  ended_ = r.done();
  // The observation from the registers, not from s_: loading s_ whole right after the four
  // stores above would wait for them to reach the cache.
  obs[0] = float(x);
  obs[1] = float(x_dot);
  obs[2] = float(theta);
  obs[3] = float(theta_dot);
  return r;
}

void CartPole::observe(std::span<float> obs) const {
  for (int i = 0; i < 4; ++i) obs[i] = float(s_[i]);
}

std::vector<double> CartPole::state() const { return {s_.begin(), s_.end()}; }

void CartPole::set_state(std::span<const double> s) {
  // Validate everything before touching the state.
  if (!started_) throw std::logic_error("CartPole-v1: set_state() before reset()");
  if (s.size() != 4)
    throw std::invalid_argument("CartPole-v1: state has " + std::to_string(s.size()) +
                                " values, expected 4 (x, x_dot, theta, theta_dot)");
  for (int i = 0; i < 4; ++i)
    if (!std::isfinite(s[i]))
      throw std::invalid_argument("CartPole-v1: state value " + std::string(kStateNames[i]) +
                                  " is " + std::to_string(s[i]) + "; a state must be finite");
  for (int i = 0; i < 4; ++i) s_[i] = s[i];
}

std::string CartPole::render() const {
  // One line: step count, then the four state variables.
  char buf[160];
  std::snprintf(buf, sizeof buf,
                "CartPole-v1 t=%d x=%+.4f x_dot=%+.4f theta=%+.4f theta_dot=%+.4f%s", t_, s_[0],
                s_[1], s_[2], s_[3], ended_ ? " (ended)" : "");
  return buf;
}

void CartPole::archive(Archive& ar) {
  archive_classic(ar, {id(), kMaxEpisodeSteps, kStateNames, rng_, s_, t_, started_, ended_});
}

}  // namespace orthorl::envs
