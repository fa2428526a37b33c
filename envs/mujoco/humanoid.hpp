// Humanoid-v4, following Gymnasium's gymnasium/envs/mujoco/humanoid_v4.py as REFERENCES.md
// section 5 describes it, on orthorl's own model (assets/humanoid.xml; MujocoEnv's step).
//
// nb = 14 bodies (the world's included), nq = 24, nv = 23, nu = 17.
//
// - Observation (376): qpos[2:] (22: root z, the root quaternion, the 17 hinges), qvel (23),
//   cinert (nb x 10), cvel (nb x 6), qfrc_actuator (23), cfrc_ext (nb x 6), every body's rows
//   with the world's, as v4 keeps them; derived quantities as the last substep left them.
// - Actions: Box(17,) float32 in [-0.4, 0.4]; frame skip 5, dt = 0.015.
// - Reward = (reward_linvel + reward_alive) - ctrl_cost, with reward_linvel = 1.25 x_velocity,
//   (x_velocity, y_velocity) = (c after - c before) / dt for the mass centre
//   c = (sum_b m_b xipos_b) / (sum_b m_b) of the bodies' xipos as mjData holds them before and
//   after the step; reward_alive = 5 on every step, the terminating one included (v4);
//   ctrl_cost = 0.1 sum(ctrl^2), NumPy's pairwise sum. No contact cost: v4 leaves it out.
//   Info: reward_linvel, reward_quadctrl (= -ctrl_cost), reward_alive, x_position and
//   y_position (of c after), distance_from_origin (|c after| in x-y), x_velocity, y_velocity,
//   and forward_reward (= reward_linvel, as Gymnasium repeats it).
// - Terminated when qpos[2] (the torso's height) after the step leaves (1.0, 2.0); truncated on
//   step 1000.
// - Reset: qpos = qpos0 + U(-1e-2, 1e-2) each (the quaternion too; MuJoCo normalises it in qpos
//   in place), then qvel = U(-1e-2, 1e-2) each.
// - State and checkpoint: the step's "before" mass centre comes from xipos as the previous step
//   left them (one substep behind qpos), which qpos and qvel do not determine: the task's
//   lagged positions are every body's xipos (MujocoTask::lagged_xipos), so state() is nq + 2 nv
//   + 3 nb values, and a set state replays the trajectory exactly (MujocoEnv).
#pragma once

#include <array>
#include <span>
#include <vector>

#include "envs/mujoco/mujoco_env.hpp"

namespace orthorl::envs {

class Humanoid : public MujocoEnv {
 public:
  Humanoid();

 private:
  void reset_model(Rng& rng) override;
  void observe(std::span<float> obs) const override;
  // The mass centre the step starts from, as Gymnasium reads it before do_simulation.
  void before_step(std::span<const float> action) override;
  StepResult evaluate(std::span<const double> qpos_before, std::span<const float> action) override;
  // The bodies' mass centre in x and y from xipos now, as Gymnasium's mass_center computes it.
  std::array<double, 2> mass_center() const;

  std::array<double, 2> before_{};  // this step's starting mass centre (before_step)
};

}  // namespace orthorl::envs
