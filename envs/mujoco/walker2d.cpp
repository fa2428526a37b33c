// Walker2d-v4 after Gymnasium's walker2d_v4.py: its observation size and healthy ranges.
#include "envs/mujoco/walker2d.hpp"

namespace orthorl::envs {

namespace {
constexpr int kObsSize = 17;  // qpos[1:] (8), qvel (9)
constexpr Health kHealth = {0.8, 2.0, -1.0, 1.0, false};
}  // namespace

Walker2d::Walker2d() : PlanarWalker("Walker2d-v4", "walker2d.xml", kObsSize, kHealth) {}

}  // namespace orthorl::envs
