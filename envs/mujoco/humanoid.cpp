// Humanoid-v4 after Gymnasium's humanoid_v4.py, reimplemented from its documented observation,
// reward and reset; the rewards in NumPy's operation order, in float64 (compiled without FMA
// contraction, as NumPy multiplies and adds apart).
#include "envs/mujoco/humanoid.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "tensor/archive.hpp"

namespace orthorl::envs {

namespace {
constexpr int kFrameSkip = 5;
constexpr int kNu = 17;   // the model's actuators
constexpr int kQuat = 3;  // qpos[3:7]: the root's quaternion
constexpr int kMaxEpisodeSteps = 1000;
// qpos[2:] 22, qvel 23, cinert 140, cvel 84, qfrc_actuator 23, cfrc_ext 84
constexpr int kObsSize = 376;
constexpr double kForwardWeight = 1.25;
constexpr double kHealthyReward = 5.0;
constexpr double kCtrlCostWeight = 0.1;
constexpr double kHealthyZLow = 1.0, kHealthyZHigh = 2.0;  // open range of qpos[2]
constexpr double kResetNoise = 1e-2;                       // qpos and qvel: U(-1e-2, 1e-2)

// sum(xs) in float64 as NumPy's pairwise sum adds n <= 128 contiguous values: left to right
// below 8, else 8 interleaved accumulators over the multiple of 8, added as a tree, then the rest.
double numpy_sum(std::span<const double> xs) {
  const size_t n = xs.size();
  assert(n <= 128);
  double s = 0;
  if (n < 8) {
    for (const double x : xs) s += x;
    return s;
  }
  // Eight accumulators over the largest multiple of 8, a tree, then the remainder in order.
  double r[8];
  for (int j = 0; j < 8; ++j) r[j] = xs[j];
  size_t i = 8;
  for (; i < n - n % 8; i += 8)
    for (int j = 0; j < 8; ++j) r[j] += xs[i + j];
  s = ((r[0] + r[1]) + (r[2] + r[3])) + ((r[4] + r[5]) + (r[6] + r[7]));
  for (; i < n; ++i) s += xs[i];
  return s;
}

}  // namespace

Humanoid::Humanoid()
    : MujocoEnv({"Humanoid-v4", "humanoid.xml", kFrameSkip, kMaxEpisodeSteps, kObsSize}) {
  // The observation's size follows the model's: (nq - 2) + nv + 22 nbody + nv.
  const mjModel& m = model();
  if (m.nu != kNu || (m.nq - 2) + 2 * m.nv + 22 * m.nbody != kObsSize)
    throw std::logic_error("Humanoid-v4: humanoid.xml has " + std::to_string(m.nu) +
                           " actuators and " + std::to_string(m.nbody) +
                           " bodies; the task needs 17 and 14");
}

std::array<double, 2> Humanoid::mass_center() const {
  const mjModel& m = model();
  const mjData& d = data();
  // np.sum(mass * xipos, axis=0): each column added body after body; np.sum(mass): pairwise.
  double x = 0, y = 0;
  for (int b = 0; b < m.nbody; ++b) {
    x += m.body_mass[b] * d.xipos[3 * b];
    y += m.body_mass[b] * d.xipos[3 * b + 1];
  }
  const double mass = numpy_sum({m.body_mass, size_t(m.nbody)});
  return {x / mass, y / mass};
}

void Humanoid::reset(std::optional<uint64_t> seed, std::span<float> obs) {
  MujocoEnv::reset(seed, obs);
  center_ = mass_center();
}

std::vector<double> Humanoid::state() const {
  std::vector<double> s = MujocoEnv::state();
  s.insert(s.end(), center_.begin(), center_.end());
  return s;
}

void Humanoid::set_state(std::span<const double> s) {
  const size_t nq = size_t(model().nq), nv = size_t(model().nv);
  const size_t full = nq + 2 * nv;
  if (s.size() != nq + nv && s.size() != full && s.size() != full + 2)
    throw std::invalid_argument(id() + ": state has " + std::to_string(s.size()) +
                                " values, expected " + std::to_string(nq + nv) + " (qpos, qvel), " +
                                std::to_string(full) + " (qpos, qvel, qacc_warmstart) or " +
                                std::to_string(full + 2) +
                                " (qpos, qvel, qacc_warmstart, the mass centre's x and y)");
  if (s.size() < full + 2) {
    MujocoEnv::set_state(s);
    center_ = mass_center();
    return;
  }
  // The stored mass centre, checked before anything changes.
  for (size_t i = full; i < full + 2; ++i)
    if (!std::isfinite(s[i]))
      throw std::invalid_argument(id() + ": state value " + std::to_string(i) + " is " +
                                  std::to_string(s[i]) + "; a state must be finite");
  // mj_forward normalised the root quaternion in qpos in place, which is not idempotent in the
  // last bit: the stored qpos goes back, so that the next step normalises it as the original did.
  MujocoEnv::set_state(s.first(full));
  std::copy(s.begin(), s.begin() + nq, data().qpos);
  center_ = {s[full], s[full + 1]};
}

void Humanoid::archive(Archive& ar) {
  // MujocoEnv's fields, then the mass centre and the root quaternion as stored: MujocoEnv's
  // restore runs mj_forward, which normalises the quaternion in qpos in place.
  MujocoEnv::archive(ar);
  std::vector<double> center(center_.begin(), center_.end());
  std::vector<double> quat(data().qpos + kQuat, data().qpos + kQuat + 4);
  ar("mass_center", center)("root_quaternion", quat);
  if (!ar.reading()) return;
  const auto finite = [](const std::vector<double>& v) {
    return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
  };
  if (center.size() != 2 || !finite(center))
    ar.fail("mass_center", "expected 2 finite values (x, y)");
  if (quat.size() != 4 || !finite(quat)) ar.fail("root_quaternion", "expected 4 finite values");
  center_ = {center[0], center[1]};
  std::copy(quat.begin(), quat.end(), data().qpos + kQuat);
}

void Humanoid::reset_model(Rng& rng) {
  mjData& d = data();
  for (int i = 0; i < model().nq; ++i) d.qpos[i] += rng.uniform(-kResetNoise, kResetNoise);
  for (int i = 0; i < model().nv; ++i) d.qvel[i] += rng.uniform(-kResetNoise, kResetNoise);
}

void Humanoid::observe(std::span<float> obs) const {
  const mjModel& m = model();
  const mjData& d = data();
  int j = 0;
  const auto put = [&](const mjtNum* xs, int n) {
    for (int i = 0; i < n; ++i) obs[j++] = float(xs[i]);
  };
  put(d.qpos + 2, m.nq - 2);
  put(d.qvel, m.nv);
  put(d.cinert, 10 * m.nbody);
  put(d.cvel, 6 * m.nbody);
  put(d.qfrc_actuator, m.nv);
  put(d.cfrc_ext, 6 * m.nbody);
}

StepResult Humanoid::evaluate(std::span<const double> /*qpos_before*/,
                              std::span<const float> /*action*/) {
  const mjData& d = data();
  const std::array<double, 2> after = mass_center();
  const double x_velocity = (after[0] - center_[0]) / dt();
  const double y_velocity = (after[1] - center_[1]) / dt();
  center_ = after;
  // ctrl holds the raw action in float64 (MuJoCo clamps the force only).
  std::array<double, kNu> ctrl_sq;
  for (int i = 0; i < kNu; ++i) ctrl_sq[i] = d.ctrl[i] * d.ctrl[i];
  const double ctrl_cost = kCtrlCostWeight * numpy_sum(ctrl_sq);
  const double forward_reward = kForwardWeight * x_velocity;
  const double healthy_reward = kHealthyReward;
  const double z = d.qpos[2];
  add_info("reward_linvel", forward_reward);
  add_info("reward_quadctrl", -ctrl_cost);
  add_info("reward_alive", healthy_reward);
  add_info("x_position", after[0]);
  add_info("y_position", after[1]);
  add_info("distance_from_origin", std::sqrt(after[0] * after[0] + after[1] * after[1]));
  add_info("x_velocity", x_velocity);
  add_info("y_velocity", y_velocity);
  add_info("forward_reward", forward_reward);
  StepResult r;
  r.reward = (forward_reward + healthy_reward) - ctrl_cost;
  r.terminated = !(kHealthyZLow < z && z < kHealthyZHigh);
  return r;
}

}  // namespace orthorl::envs
