// Pusher-v4, following Gymnasium's gymnasium/envs/mujoco/pusher_v4.py as REFERENCES.md section 5
// describes it, on orthorl's own model (assets/pusher.xml; MujocoEnv's step).
//
// - Observation (23): qpos[0:7] and qvel[0:7] (the arm's joints), then the positions (xpos,
//   Gymnasium's get_body_com) of the bodies tips_arm, object and goal, 3 each.
// - Actions: Box(7,) float32 in [-2, 2]; frame skip 5, dt = 0.05.
// - Reward = reward_dist + 0.1 reward_ctrl + 0.5 reward_near, computed BEFORE the step from the
//   body positions the simulation holds then (v4): reward_near = -|object - tips_arm|,
//   reward_dist = -|object - goal|, reward_ctrl = -sum(a^2) on the raw action. Info: reward_dist,
//   reward_ctrl (v4's two) and reward_near, each unweighted as v4 computes it.
// - Never terminated; truncated on step 100.
// - Reset: the arm at qpos0 (no noise); the object at (obj_slidey, obj_slidex) = (U(-0.3, 0),
//   U(-0.2, 0.2)), drawn again until it lies more than 0.17 from the goal, which is at (0, 0);
//   qvel = U(-0.005, 0.005) each, then the last 4 (object and goal) set to 0.
//
// Body positions lag qpos by one substep after a step (MujocoEnv's step has no mj_forward after
// it), and the next step's reward reads them: tips_arm, object and goal are the task's lagged
// bodies, so the state (qpos, qvel, qacc_warmstart, then their 9 coordinates) and the
// checkpoint hold them (MujocoEnv).
#pragma once

#include <array>

#include "envs/mujoco/mujoco_env.hpp"

namespace orthorl::envs {

class Pusher : public MujocoEnv {
 public:
  static constexpr int kBodies = 3;  // tips_arm, object, goal

  Pusher();


 private:
  void reset_model(Rng& rng) override;
  void observe(std::span<float> obs) const override;
  void before_step(std::span<const float> action) override;
  StepResult evaluate(std::span<const double> qpos_before, std::span<const float> action) override;

  std::array<int, kBodies> bodies_{};         // body ids of tips_arm, object, goal
  double reward_near_ = 0, reward_dist_ = 0;  // of the step being taken, from before it
};

}  // namespace orthorl::envs
