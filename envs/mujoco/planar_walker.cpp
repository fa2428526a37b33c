// Hopper-v4 and Walker2d-v4's shared observation, reward, termination and reset, reimplemented
// from Gymnasium's documented definitions; the rewards in Python's operation order, in float64.
#include "envs/mujoco/planar_walker.hpp"

#include <algorithm>

namespace orthorl::envs {

namespace {
constexpr int kFrameSkip = 4;
constexpr int kMaxEpisodeSteps = 1000;
constexpr double kForwardWeight = 1.0;
constexpr double kHealthyReward = 1.0;
constexpr double kCtrlCostWeight = 1e-3;
constexpr double kResetNoise = 5e-3;  // qpos and qvel: U(-5e-3, 5e-3)
constexpr double kObsVelocityClip = 10;
constexpr double kStateRange = 100;   // Hopper: qpos[2:] and qvel inside (-100, 100)
}  // namespace

PlanarWalker::PlanarWalker(std::string id, std::string model_file, int obs_size, Health health)
    : MujocoEnv({std::move(id), std::move(model_file), kFrameSkip, kMaxEpisodeSteps, obs_size}),
      health_(health) {}

void PlanarWalker::reset_model(Rng& rng) {
  mjData& d = data();
  for (int i = 0; i < model().nq; ++i) d.qpos[i] += rng.uniform(-kResetNoise, kResetNoise);
  for (int i = 0; i < model().nv; ++i) d.qvel[i] += rng.uniform(-kResetNoise, kResetNoise);
}

void PlanarWalker::observe(std::span<float> obs) const {
  const mjData& d = data();
  int j = 0;
  for (int i = 1; i < model().nq; ++i) obs[j++] = float(d.qpos[i]);
  for (int i = 0; i < model().nv; ++i)
    obs[j++] = float(std::clamp(d.qvel[i], -kObsVelocityClip, kObsVelocityClip));
}

bool PlanarWalker::healthy() const {
  const mjData& d = data();
  const double z = d.qpos[1], angle = d.qpos[2];
  if (health_.state_in_range) {
    const auto inside = [](double v) { return -kStateRange < v && v < kStateRange; };
    if (!std::all_of(d.qpos + 2, d.qpos + model().nq, inside)) return false;
    if (!std::all_of(d.qvel, d.qvel + model().nv, inside)) return false;
  }
  return health_.z_low < z && z < health_.z_high && health_.angle_low < angle &&
         angle < health_.angle_high;
}

StepResult PlanarWalker::evaluate(std::span<const double> qpos_before,
                                  std::span<const float> action) {
  const double x_after = data().qpos[0];
  const double x_velocity = (x_after - qpos_before[0]) / dt();
  const double ctrl_cost = kCtrlCostWeight * sum_of_squares(action);
  const double forward_reward = kForwardWeight * x_velocity;
  const double healthy_reward = kHealthyReward;
  add_info("x_position", x_after);
  add_info("x_velocity", x_velocity);
  add_info("reward_forward", forward_reward);
  add_info("reward_ctrl", -ctrl_cost);
  add_info("reward_survive", healthy_reward);
  StepResult r;
  r.reward = (forward_reward + healthy_reward) - ctrl_cost;
  r.terminated = !healthy();
  return r;
}

}  // namespace orthorl::envs
