// Pusher-v4 after Gymnasium's pusher_v4.py, reimplemented from its documented observation,
// reward and reset; the rewards in Python's operation order, in float64 (this file is compiled
// without FMA contraction, envs/CMakeLists.txt).
#include "envs/mujoco/pusher.hpp"

#include <cmath>
#include <stdexcept>
#include <string>


namespace orthorl::envs {

namespace {
constexpr int kFrameSkip = 5;
constexpr int kMaxEpisodeSteps = 100;
constexpr int kArmJoints = 7;                 // qpos[0:7], qvel[0:7]
constexpr int kObsSize = 2 * kArmJoints + 9;  // joints, then tips_arm, object, goal
constexpr const char* kBodyNames[Pusher::kBodies] = {"tips_arm", "object", "goal"};
constexpr double kCtrlWeight = 0.1;
constexpr double kNearWeight = 0.5;
constexpr double kObjectYLow = -0.3, kObjectYHigh = 0.0;  // obj_slidey
constexpr double kObjectXLow = -0.2, kObjectXHigh = 0.2;  // obj_slidex
constexpr double kMinGoalDistance = 0.17;                 // the object starts farther than this
constexpr double kVelocityNoise = 0.005;                  // qvel: U(-0.005, 0.005)

// |a - b| of two 3-vectors as np.linalg.norm gives it: the square root of a left-to-right dot.
double distance(const double* a, const double* b) {
  const double x = a[0] - b[0], y = a[1] - b[1], z = a[2] - b[2];
  return std::sqrt(x * x + y * y + z * z);
}

}  // namespace

Pusher::Pusher()
    : MujocoEnv({"Pusher-v4",
                 "pusher.xml",
                 kFrameSkip,
                 kMaxEpisodeSteps,
                 kObsSize,
                 {kBodyNames[0], kBodyNames[1], kBodyNames[2]}}) {
  for (int b = 0; b < kBodies; ++b) {
    bodies_[b] = mj_name2id(&model(), mjOBJ_BODY, kBodyNames[b]);
    if (bodies_[b] < 0)
      throw std::invalid_argument("Pusher-v4: the model has no body '" +
                                  std::string(kBodyNames[b]) + "'");
  }
}

void Pusher::reset_model(Rng& rng) {
  mjData& d = data();
  const int nq = model().nq, nv = model().nv;
  // The object, by rejection, until it lies more than 0.17 from the goal at (0, 0).
  double y = 0, x = 0;
  do {
    y = rng.uniform(kObjectYLow, kObjectYHigh);
    x = rng.uniform(kObjectXLow, kObjectXHigh);
  } while (!(std::sqrt(y * y + x * x) > kMinGoalDistance));
  d.qpos[nq - 4] = y;
  d.qpos[nq - 3] = x;
  d.qpos[nq - 2] = 0;
  d.qpos[nq - 1] = 0;
  // Every velocity drawn, then the object's and the goal's set to 0.
  for (int i = 0; i < nv; ++i) d.qvel[i] += rng.uniform(-kVelocityNoise, kVelocityNoise);
  for (int i = nv - 4; i < nv; ++i) d.qvel[i] = 0;
}

void Pusher::observe(std::span<float> obs) const {
  const mjData& d = data();
  int j = 0;
  for (int i = 0; i < kArmJoints; ++i) obs[j++] = float(d.qpos[i]);
  for (int i = 0; i < kArmJoints; ++i) obs[j++] = float(d.qvel[i]);
  for (const int b : bodies_)
    for (int c = 0; c < 3; ++c) obs[j++] = float(d.xpos[3 * b + c]);
}

void Pusher::before_step(std::span<const float>) {
  // v4 charges the distances of the positions the simulation holds before it steps.
  const mjData& d = data();
  const double* tips = d.xpos + 3 * bodies_[0];
  const double* object = d.xpos + 3 * bodies_[1];
  const double* goal = d.xpos + 3 * bodies_[2];
  reward_near_ = -distance(object, tips);
  reward_dist_ = -distance(object, goal);
}

StepResult Pusher::evaluate(std::span<const double>, std::span<const float> action) {
  const double reward_ctrl = -sum_of_squares(action);
  add_info("reward_dist", reward_dist_);
  add_info("reward_ctrl", reward_ctrl);
  add_info("reward_near", reward_near_);
  StepResult r;
  r.reward = reward_dist_ + kCtrlWeight * reward_ctrl + kNearWeight * reward_near_;
  return r;
}

}  // namespace orthorl::envs
