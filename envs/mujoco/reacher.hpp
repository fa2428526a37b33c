// Reacher-v4, following Gymnasium's gymnasium/envs/mujoco/reacher_v4.py as REFERENCES.md
// section 5 describes it, on orthorl's own model (assets/reacher.xml; MujocoEnv's step).
//
// - Observation (11): cos(qpos[0:2]), sin(qpos[0:2]), qpos[2:4] (the target), qvel[0:2], then
//   fingertip - target (x, y and z: v4 keeps z), from the bodies' xpos.
// - Actions: Box(2,) float32 in [-1, 1]; frame skip 2, dt = 0.02.
// - Reward = reward_dist + reward_ctrl, both computed BEFORE the physics (v4), from the state
//   the step starts from: reward_dist = -1 |fingertip - target| (xpos as mjData holds them, so
//   after a step they lag qpos by one substep, as in Gymnasium), reward_ctrl = -1 sum(a^2) on
//   the raw action (Gymnasium's weight is 1 in the code; its docstring's 0.1 is not used).
//   Info: reward_dist, reward_ctrl.
// - Never terminated; truncated on step 50.
// - State: qpos, qvel, the warm start, then the fingertip's and the target's xpos (4 + 8 + 6):
//   the positions the next reward reads, which lag qpos after a step (MujocoEnv's lagged bodies).
// - Reset: qpos = qpos0 + U(-0.1, 0.1) each; then the goal g = U(-0.2, 0.2)^2, drawn again until
//   |g| < 0.2, written to qpos[2:4]; then qvel = U(-0.005, 0.005) each, with qvel[2:4] = 0.
#pragma once

#include <array>

#include "envs/mujoco/mujoco_env.hpp"

namespace orthorl::envs {

class Reacher : public MujocoEnv {
 public:
  Reacher();

 private:
  void reset_model(Rng& rng) override;
  void observe(std::span<float> obs) const override;
  void before_step(std::span<const float> action) override;
  StepResult evaluate(std::span<const double> qpos_before, std::span<const float> action) override;
  // fingertip - target in world coordinates, from mjData's xpos.
  std::array<double, 3> fingertip_to_target() const;

  int fingertip_ = -1, target_ = -1;          // body ids
  double reward_dist_ = 0, reward_ctrl_ = 0;  // this step's, from before its physics
};

}  // namespace orthorl::envs
