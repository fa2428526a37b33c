#include "envs/registry.hpp"

#include "envs/classic/acrobot.hpp"
#include "envs/classic/cartpole.hpp"
#include "envs/classic/pendulum.hpp"
#include "envs/minatar/games.hpp"
#include "envs/minatar/minatar_options.hpp"
#include "envs/mujoco/half_cheetah.hpp"
#include "envs/mujoco/hopper.hpp"
#include "envs/mujoco/humanoid.hpp"
#include "envs/mujoco/mujoco_options.hpp"
#include "envs/mujoco/pusher.hpp"
#include "envs/mujoco/reacher.hpp"
#include "envs/mujoco/walker2d.hpp"
#include "tensor/error.hpp"

namespace orthorl::envs {

namespace {

struct Registration {
  const char* id;
  EnvPtr (*make)(const std::string& id, const EnvOptions& options);  // the family's checks
};

// Classic control takes no options.
template <class E>
EnvPtr without_options(const std::string& id, const EnvOptions& options) {
  options.check_keys(id, {});
  return std::make_unique<E>();
}

// A MuJoCo task with the options every task takes.
template <class E>
EnvPtr mujoco(const std::string& id, const EnvOptions& options) {
  auto env = std::make_unique<E>();
  env->set_options(mujoco_options(id, options));
  return env;
}

// A MinAtar game with its family's options.
template <EnvPtr (*MakeGame)(const MinAtarOptions&)>
EnvPtr minatar(const std::string& id, const EnvOptions& options) {
  return MakeGame(minatar_options(id, options));
}

// The registered environments, one line each.
constexpr Registration kRegistry[] = {
    {"CartPole-v1", without_options<CartPole>},
    {"Acrobot-v1", without_options<Acrobot>},
    {"Pendulum-v1", without_options<Pendulum>},
    {"Breakout-MinAtar", minatar<make_breakout>},
    {"SpaceInvaders-MinAtar", minatar<make_space_invaders>},
    {"Freeway-MinAtar", minatar<make_freeway>},
    {"Asterix-MinAtar", minatar<make_asterix>},
    {"Seaquest-MinAtar", minatar<make_seaquest>},
    {"HalfCheetah-v4", mujoco<HalfCheetah>},
    {"Hopper-v4", mujoco<Hopper>},
    {"Walker2d-v4", mujoco<Walker2d>},
    {"Reacher-v4", mujoco<Reacher>},
    {"Humanoid-v4", mujoco<Humanoid>},
    {"Pusher-v4", mujoco<Pusher>},
};

std::string known_ids() {
  std::string s;
  for (const Registration& r : kRegistry) s += (s.empty() ? "" : ", ") + std::string(r.id);
  return s;
}

}  // namespace

EnvPtr make(const std::string& id, const EnvOptions& options) {
  for (const Registration& r : kRegistry)
    if (id == r.id) return r.make(id, options);
  throw InputError("unknown env '" + id + "'; known: " + known_ids());
}

std::vector<std::string> registered_ids() {
  std::vector<std::string> ids;
  for (const Registration& r : kRegistry) ids.push_back(r.id);
  return ids;
}

}  // namespace orthorl::envs
