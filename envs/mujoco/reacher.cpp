// Reacher-v4 after Gymnasium's reacher_v4.py, reimplemented from its documented observation,
// reward and reset; the rewards in Python's operation order, in float64.
#include "envs/mujoco/reacher.hpp"

#include <cmath>
#include <stdexcept>

namespace orthorl::envs {

namespace {
constexpr int kFrameSkip = 2;
constexpr int kMaxEpisodeSteps = 50;
constexpr int kObsSize = 11;  // cos (2), sin (2), target (2), qvel (2), fingertip - target (3)
constexpr double kDistWeight = 1.0;
constexpr double kCtrlWeight = 1.0;
constexpr double kQposNoise = 0.1;    // qpos: U(-0.1, 0.1)
constexpr double kGoalRange = 0.2;    // goal: U(-0.2, 0.2)^2 with |goal| < 0.2
constexpr double kQvelNoise = 0.005;  // qvel: U(-0.005, 0.005), the target's set to 0

int body_id(const mjModel& m, const char* name) {
  const int id = mj_name2id(&m, mjOBJ_BODY, name);
  if (id < 0) throw std::invalid_argument(std::string("Reacher-v4: the model has no body ") + name);
  return id;
}
}  // namespace

Reacher::Reacher()
    : MujocoEnv({"Reacher-v4",
                 "reacher.xml",
                 kFrameSkip,
                 kMaxEpisodeSteps,
                 kObsSize,
                 {"fingertip", "target"}}),
      fingertip_(body_id(model(), "fingertip")),
      target_(body_id(model(), "target")) {}

void Reacher::reset_model(Rng& rng) {
  mjData& d = data();
  for (int i = 0; i < model().nq; ++i) d.qpos[i] += rng.uniform(-kQposNoise, kQposNoise);
  // The goal by rejection inside the disc of radius 0.2.
  double gx = 0, gy = 0;
  do {
    gx = rng.uniform(-kGoalRange, kGoalRange);
    gy = rng.uniform(-kGoalRange, kGoalRange);
  } while (!(std::sqrt(gx * gx + gy * gy) < kGoalRange));
  d.qpos[2] = gx;
  d.qpos[3] = gy;
  for (int i = 0; i < model().nv; ++i) d.qvel[i] += rng.uniform(-kQvelNoise, kQvelNoise);
  d.qvel[2] = 0;
  d.qvel[3] = 0;
}

std::array<double, 3> Reacher::fingertip_to_target() const {
  const double* f = data().xpos + 3 * fingertip_;
  const double* g = data().xpos + 3 * target_;
  return {f[0] - g[0], f[1] - g[1], f[2] - g[2]};
}

void Reacher::observe(std::span<float> obs) const {
  const mjData& d = data();
  const std::array<double, 3> v = fingertip_to_target();
  // cos and sin of the two angles, the target, the two joint speeds, fingertip - target.
  const double* q = d.qpos;
  const double values[kObsSize] = {
      std::cos(q[0]), std::cos(q[1]), std::sin(q[0]), std::sin(q[1]), q[2], q[3],
      d.qvel[0],      d.qvel[1],      v[0],           v[1],           v[2]};
  for (int i = 0; i < kObsSize; ++i) obs[i] = float(values[i]);
}

void Reacher::before_step(std::span<const float> action) {
  // v4's reward: the distance the step starts from, the ctrl cost of the raw action.
  const std::array<double, 3> v = fingertip_to_target();
  reward_dist_ = -std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) * kDistWeight;
  reward_ctrl_ = -sum_of_squares(action) * kCtrlWeight;
}

StepResult Reacher::evaluate(std::span<const double>, std::span<const float>) {
  add_info("reward_dist", reward_dist_);
  add_info("reward_ctrl", reward_ctrl_);
  StepResult r;
  r.reward = reward_dist_ + reward_ctrl_;
  return r;
}

}  // namespace orthorl::envs
