// Walker2d-v4, following Gymnasium's gymnasium/envs/mujoco/walker2d_v4.py (REFERENCES.md
// section 5) on orthorl's own model (assets/walker2d.xml, the v4 feet: left 1.9, right 0.9).
// The step, reward, reset and observation are PlanarWalker's (planar_walker.hpp); the task's
// own figures:
// - Observation (17): qpos[1:] (8), clip(qvel, -10, 10) (9). Actions: Box(6,) in [-1, 1].
// - Healthy: z = qpos[1] in (0.8, 2.0) and angle qpos[2] in (-1, 1); no range test on the rest.
#pragma once

#include "envs/mujoco/planar_walker.hpp"

namespace orthorl::envs {

class Walker2d : public PlanarWalker {
 public:
  Walker2d();
};

}  // namespace orthorl::envs
