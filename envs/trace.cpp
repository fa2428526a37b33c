#include "envs/trace.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "envs/mujoco/mujoco_env.hpp"
#include "tensor/error.hpp"

namespace orthorl::envs {

namespace {
// A double with 17 significant digits, always looking like a float ("1.0", not "1").
void append_number(std::string& out, double v) {
  if (!std::isfinite(v)) {
    out += "null";
    return;
  }
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  out += buf;
  bool has_point = false;
  for (const char* c = buf; *c; ++c) has_point |= (*c == '.' || *c == 'e');
  if (!has_point) out += ".0";
}

template <class T>
void append_array(std::string& out, const std::vector<T>& xs) {
  out += '[';
  for (size_t i = 0; i < xs.size(); ++i) {
    if (i) out += ", ";
    append_number(out, double(xs[i]));
  }
  out += ']';
}

// A MuJoCo task's qpos, qvel and last info into s; nothing for other envs.
void record_physics(const Env& env, TraceStep& s) {
  const auto* m = dynamic_cast<const MujocoEnv*>(&env);
  if (!m) return;
  const mjData& d = m->data();
  s.qpos.assign(d.qpos, d.qpos + m->model().nq);
  s.qvel.assign(d.qvel, d.qvel + m->model().nv);
  s.info.clear();
  if (s.t > 0)
    for (const InfoItem& item : m->info()) s.info.emplace_back(item.name, item.value);
}

// The steps of a trace whose actions are checked: action_of(t) for t in [0, count).
template <typename ActionOf>
std::vector<TraceStep> run(Env& env, std::span<const double> state, size_t count,
                           const ActionOf& action_of, uint64_t seed) {
  std::vector<float> obs(env.observation_space().numel());
  env.reset(seed, obs);
  // Whether the env exposes its state decides the "state" field once.
  bool exposes_state = true;
  try {
    env.state();
  } catch (const std::invalid_argument&) {
    exposes_state = false;
  }
  // Row 0: the reset, before a given state replaces the reset's.
  std::vector<TraceStep> steps(1);
  if (exposes_state) steps[0].state = env.state();
  steps[0].obs = obs;
  record_physics(env, steps[0]);
  // The state is the user's: one the env refuses is bad input.
  try {
    if (!state.empty()) env.set_state(state);
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());
  }
  // One row per step until the actions run out or the episode ends.
  for (size_t t = 0; t < count; ++t) {
    TraceStep s;
    s.t = int(t + 1);
    s.result = env.step(action_of(t), obs);
    if (exposes_state) s.state = env.state();
    s.obs = obs;
    record_physics(env, s);
    steps.push_back(std::move(s));
    if (steps.back().result.done()) break;
  }
  return steps;
}
}  // namespace

std::vector<TraceStep> trace(Env& env, std::span<const double> state, std::span<const int> actions,
                             uint64_t seed) {
  // Refuse bad actions before anything runs.
  const Space& space = env.action_space();
  for (size_t t = 0; t < actions.size(); ++t)
    if (const std::string why = space.refusal(actions[t]); !why.empty())
      throw InputError(env.id() + ": action number " + std::to_string(t) + " in the list: " + why);
  return run(
      env, state, actions.size(), [actions](size_t t) { return ActionView(actions[t]); }, seed);
}

std::vector<TraceStep> trace(Env& env, std::span<const double> state,
                             std::span<const float> actions, uint64_t seed) {
  // Whole actions of finite floats, before anything runs.
  const Space& space = env.action_space();
  const size_t a = size_t(space.numel());
  if (space.kind != Space::Kind::kBox || actions.size() % a != 0)
    throw InputError(env.id() + ": " + std::to_string(actions.size()) + " floats are not whole " +
                     "actions of " + space.str());
  for (size_t t = 0; t < actions.size() / a; ++t)
    if (const std::string why = space.refusal(actions.subspan(t * a, a), /*check_bounds=*/false);
        !why.empty())
      throw InputError(env.id() + ": action number " + std::to_string(t) + " in the list: " + why);
  return run(
      env, state, actions.size() / a,
      [actions, a](size_t t) { return ActionView(actions.subspan(t * a, a)); }, seed);
}

std::string to_json(const TraceStep& step) {
  std::string out = "{\"t\": " + std::to_string(step.t) + ", \"state\": ";
  append_array(out, step.state);
  out += ", \"obs\": ";
  append_array(out, step.obs);
  out += ", \"reward\": ";
  append_number(out, step.result.reward);
  out += ", \"terminated\": ";
  out += step.result.terminated ? "true" : "false";
  out += ", \"truncated\": ";
  out += step.result.truncated ? "true" : "false";
  if (!step.qpos.empty()) {
    out += ", \"qpos\": ";
    append_array(out, step.qpos);
    out += ", \"qvel\": ";
    append_array(out, step.qvel);
    out += ", \"info\": {";
    for (size_t i = 0; i < step.info.size(); ++i) {
      out += (i ? ", \"" : "\"") + step.info[i].first + "\": ";
      append_number(out, step.info[i].second);
    }
    out += "}, \"unstable\": ";
    out += step.result.unstable ? "true" : "false";
  }
  out += '}';
  return out;
}

}  // namespace orthorl::envs
