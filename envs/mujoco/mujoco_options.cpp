#include "envs/mujoco/mujoco_options.hpp"

#include <string_view>

namespace orthorl::envs {

namespace {
constexpr std::string_view kKeys[] = {"action_repeat", "max_episode_steps"};
}  // namespace

MujocoOptions mujoco_options(const std::string& id, const EnvOptions& options) {
  options.check_keys(id, kKeys);
  MujocoOptions m;
  if (const std::string* v = options.find("action_repeat"))
    m.action_repeat = option_count("action_repeat", *v, 1, "a whole number of repeats >= 1");
  if (const std::string* v = options.find("max_episode_steps"))
    m.max_episode_steps = option_count("max_episode_steps", *v, 1, "a whole number of steps >= 1");
  return m;
}

}  // namespace orthorl::envs
