// The part Hopper-v4 and Walker2d-v4 share (gymnasium/envs/mujoco/hopper_v4.py and
// walker2d_v4.py as REFERENCES.md section 5 describes them): a planar body whose qpos starts
// with rootx, rootz (the torso's height) and rooty (its pitch).
//
// - Observation: qpos[1:], then clip(qvel, -10, 10).
// - Reward = (reward_forward + reward_survive) - ctrl_cost, with reward_forward = 1.0 x_velocity
//   (x_velocity = (qpos[0] after - qpos[0] before) / dt), reward_survive = 1.0 on every step, the
//   terminating one included (v4 pays it whenever termination on an unhealthy state is on), and
//   ctrl_cost = 1e-3 sum(a^2) on the raw action. Info: x_position, x_velocity, reward_forward,
//   reward_ctrl (= -ctrl_cost), reward_survive.
// - Terminated when the state after the step is unhealthy: healthy means z = qpos[1] and the
//   angle qpos[2] lie strictly inside the task's ranges and, where the task asks for it, every
//   entry of qpos[2:] and of the unclipped qvel lies strictly inside (-100, 100).
// - Reset: qpos = qpos0 + U(-5e-3, 5e-3) each, then qvel = U(-5e-3, 5e-3) each.
// - Frame skip 4 (dt = 0.008), truncated on step 1000.
#pragma once

#include "envs/mujoco/mujoco_env.hpp"

namespace orthorl::envs {

// What "healthy" means for one task.
struct Health {
  double z_low, z_high;          // (z_low, z_high), open
  double angle_low, angle_high;  // (angle_low, angle_high), open
  bool state_in_range;           // also qpos[2:] and qvel inside (-100, 100)
};

class PlanarWalker : public MujocoEnv {
 protected:
  PlanarWalker(std::string id, std::string model_file, int obs_size, Health health);

 private:
  void reset_model(Rng& rng) override;
  void observe(std::span<float> obs) const override;
  StepResult evaluate(std::span<const double> qpos_before, std::span<const float> action) override;
  bool healthy() const;

  Health health_;
};

}  // namespace orthorl::envs
