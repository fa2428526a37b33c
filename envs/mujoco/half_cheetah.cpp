// HalfCheetah-v4 after Gymnasium's half_cheetah_v4.py, reimplemented from its documented
// observation, reward and reset; the rewards in Python's operation order, in float64.
#include "envs/mujoco/half_cheetah.hpp"

namespace orthorl::envs {

namespace {
constexpr int kFrameSkip = 5;
constexpr int kMaxEpisodeSteps = 1000;
constexpr int kObsSize = 17;              // qpos[1:] (8), qvel (9)
constexpr double kForwardWeight = 1.0;
constexpr double kCtrlCostWeight = 0.1;
constexpr double kResetNoise = 0.1;       // qpos: U(-0.1, 0.1); qvel: 0.1 N(0, 1)
}  // namespace

HalfCheetah::HalfCheetah()
    : MujocoEnv({"HalfCheetah-v4", "half_cheetah.xml", kFrameSkip, kMaxEpisodeSteps, kObsSize}) {}

void HalfCheetah::reset_model(Rng& rng) {
  mjData& d = data();
  for (int i = 0; i < model().nq; ++i) d.qpos[i] += rng.uniform(-kResetNoise, kResetNoise);
  for (int i = 0; i < model().nv; ++i) d.qvel[i] += kResetNoise * rng.normal();
}

void HalfCheetah::observe(std::span<float> obs) const {
  const mjData& d = data();
  int j = 0;
  for (int i = 1; i < model().nq; ++i) obs[j++] = float(d.qpos[i]);
  for (int i = 0; i < model().nv; ++i) obs[j++] = float(d.qvel[i]);
}

StepResult HalfCheetah::evaluate(std::span<const double> qpos_before,
                                 std::span<const float> action) {
  const double x_after = data().qpos[0];
  const double x_velocity = (x_after - qpos_before[0]) / dt();
  const double ctrl_cost = kCtrlCostWeight * sum_of_squares(action);
  const double forward_reward = kForwardWeight * x_velocity;
  add_info("x_position", x_after);
  add_info("x_velocity", x_velocity);
  add_info("reward_run", forward_reward);
  add_info("reward_ctrl", -ctrl_cost);
  StepResult r;
  r.reward = forward_reward - ctrl_cost;
  return r;
}

}  // namespace orthorl::envs
