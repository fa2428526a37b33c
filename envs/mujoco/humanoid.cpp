// Humanoid-v4 after Gymnasium's humanoid_v4.py, reimplemented from its documented observation,
// reward and reset; the rewards in NumPy's operation order, in float64 (compiled without FMA
// contraction, as NumPy multiplies and adds apart).
#include "envs/mujoco/humanoid.hpp"

#include <cassert>
#include <cmath>
#include <stdexcept>
#include <string>

namespace orthorl::envs {

namespace {
constexpr int kFrameSkip = 5;
constexpr int kNu = 17;   // the model's actuators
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
    : MujocoEnv({"Humanoid-v4", "humanoid.xml", kFrameSkip, kMaxEpisodeSteps, kObsSize,
                 /*lagged_bodies=*/{}, /*lagged_xipos=*/true}) {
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

void Humanoid::before_step(std::span<const float> /*action*/) { before_ = mass_center(); }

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
  const double x_velocity = (after[0] - before_[0]) / dt();
  const double y_velocity = (after[1] - before_[1]) / dt();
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
