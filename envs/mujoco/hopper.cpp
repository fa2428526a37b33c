// Hopper-v4 after Gymnasium's hopper_v4.py: its observation size and healthy ranges.
#include "envs/mujoco/hopper.hpp"

#include <limits>

namespace orthorl::envs {

namespace {
constexpr int kObsSize = 11;  // qpos[1:] (5), qvel (6)
constexpr Health kHealth = {0.7, std::numeric_limits<double>::infinity(), -0.2, 0.2, true};
}  // namespace

Hopper::Hopper() : PlanarWalker("Hopper-v4", "hopper.xml", kObsSize, kHealth) {}

}  // namespace orthorl::envs
