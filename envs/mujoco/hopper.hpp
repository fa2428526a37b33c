// Hopper-v4, following Gymnasium's gymnasium/envs/mujoco/hopper_v4.py (REFERENCES.md section 5)
// on orthorl's own model (assets/hopper.xml). The step, reward, reset and observation are
// PlanarWalker's (planar_walker.hpp); the task's own figures:
// - Observation (11): qpos[1:] (5), clip(qvel, -10, 10) (6). Actions: Box(3,) in [-1, 1].
// - Healthy: z = qpos[1] > 0.7, angle qpos[2] in (-0.2, 0.2), and every entry of qpos[2:] and
//   of qvel in (-100, 100).
#pragma once

#include "envs/mujoco/planar_walker.hpp"

namespace orthorl::envs {

class Hopper : public PlanarWalker {
 public:
  Hopper();
};

}  // namespace orthorl::envs
