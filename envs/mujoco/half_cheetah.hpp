// HalfCheetah-v4, following Gymnasium's gymnasium/envs/mujoco/half_cheetah_v4.py as REFERENCES.md
// section 5 describes it, on orthorl's own model (assets/half_cheetah.xml; MujocoEnv's step).
//
// - Observation (17): qpos[1:] (rootz, rooty and the six leg angles), then qvel (9).
// - Actions: Box(6,) float32 in [-1, 1]; frame skip 5, dt = 0.05.
// - Reward = reward_run + reward_ctrl, with reward_run = 1.0 x_velocity,
//   x_velocity = (qpos[0] after - qpos[0] before) / dt, and reward_ctrl = -0.1 sum(a^2) on the
//   raw action. Info: x_position, x_velocity, reward_run, reward_ctrl.
// - Never terminated; truncated on step 1000.
// - Reset: qpos = qpos0 + U(-0.1, 0.1) each, then qvel = 0.1 N(0, 1) each, from the env's Rng.
#pragma once

#include "envs/mujoco/mujoco_env.hpp"

namespace orthorl::envs {

class HalfCheetah : public MujocoEnv {
 public:
  HalfCheetah();

 private:
  void reset_model(Rng& rng) override;
  void observe(std::span<float> obs) const override;
  StepResult evaluate(std::span<const double> qpos_before, std::span<const float> action) override;
};

}  // namespace orthorl::envs
