// Pusher-v4 after Gymnasium's pusher_v4.py, reimplemented from its documented observation,
// reward and reset; the rewards in Python's operation order, in float64 (this file is compiled
// without FMA contraction, envs/CMakeLists.txt).
#include "envs/mujoco/pusher.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "tensor/archive.hpp"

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

int first_not_finite(std::span<const double> xs) {
  for (size_t i = 0; i < xs.size(); ++i)
    if (!std::isfinite(xs[i])) return int(i);
  return -1;
}
}  // namespace

Pusher::Pusher() : MujocoEnv({"Pusher-v4", "pusher.xml", kFrameSkip, kMaxEpisodeSteps, kObsSize}) {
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

StepResult Pusher::step(ActionView action, std::span<float> obs) {
  // v4 charges the distances of the positions the simulation holds before it steps.
  const mjData& d = data();
  const double* tips = d.xpos + 3 * bodies_[0];
  const double* object = d.xpos + 3 * bodies_[1];
  const double* goal = d.xpos + 3 * bodies_[2];
  reward_near_ = -distance(object, tips);
  reward_dist_ = -distance(object, goal);
  return MujocoEnv::step(action, obs);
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

std::vector<double> Pusher::body_positions() const {
  std::vector<double> xyz;
  for (const int b : bodies_) xyz.insert(xyz.end(), data().xpos + 3 * b, data().xpos + 3 * b + 3);
  return xyz;
}

void Pusher::set_body_positions(std::span<const double> xyz) {
  for (int b = 0; b < kBodies; ++b)
    for (int c = 0; c < 3; ++c) data().xpos[3 * bodies_[b] + c] = xyz[3 * b + c];
}

std::vector<double> Pusher::state() const {
  std::vector<double> s = MujocoEnv::state();
  const std::vector<double> xyz = body_positions();
  s.insert(s.end(), xyz.begin(), xyz.end());
  return s;
}

void Pusher::set_state(std::span<const double> s) {
  const size_t nq = size_t(model().nq), nv = size_t(model().nv);
  const size_t full = nq + 2 * nv, with_bodies = full + 3 * kBodies;
  if (s.size() != with_bodies) {
    if (s.size() != nq + nv && s.size() != full)
      throw std::invalid_argument(
          "Pusher-v4: state has " + std::to_string(s.size()) + " values, expected " +
          std::to_string(nq + nv) + " (qpos, qvel), " + std::to_string(full) +
          " (qpos, qvel, qacc_warmstart) or " + std::to_string(with_bodies) +
          " (qpos, qvel, qacc_warmstart, the positions of tips_arm, object and goal)");
    return MujocoEnv::set_state(s);
  }
  // The positions are checked before MujocoEnv checks and sets the rest.
  const std::span<const double> xyz = s.subspan(full);
  if (const int i = first_not_finite(xyz); i >= 0)
    throw std::invalid_argument("Pusher-v4: state value " + std::to_string(full + i) + " is " +
                                std::to_string(xyz[i]) + "; a state must be finite");
  MujocoEnv::set_state(s.first(full));
  set_body_positions(xyz);
}

void Pusher::archive(Archive& ar) {
  MujocoEnv::archive(ar);
  std::vector<double> xyz = body_positions();
  ar("body_xpos", xyz);
  if (!ar.reading()) return;
  if (xyz.size() != 3 * kBodies)
    ar.fail("body_xpos", std::to_string(xyz.size()) + " values stored; Pusher-v4 has " +
                             std::to_string(3 * kBodies) + " (tips_arm, object, goal)");
  if (const int i = first_not_finite(xyz); i >= 0)
    ar.fail("body_xpos", "value " + std::to_string(i) + " is " + std::to_string(xyz[i]) +
                             "; a position is finite");
  set_body_positions(xyz);
}

}  // namespace orthorl::envs
