#include "envs/checker.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <utility>

#include "tensor/rng.hpp"

namespace orthorl::envs {

namespace {
constexpr int kPrimeSteps = 64;      // action-0 steps before a seeded run
constexpr int kRoundTripSteps = 20;  // steps replayed from a saved state
constexpr int kRoundTripWarmup = 5;  // steps before the state is saved

// What one check found; check_env() adds the name.
struct Outcome {
  bool ok = false;
  std::string detail;
  bool skipped = false;
};

// Everything a run of steps produced, compared byte for byte.
struct Trajectory {
  std::vector<float> obs;  // reset observation, then one per step, concatenated
  std::vector<double> reward;
  std::vector<uint8_t> terminated, truncated;
  bool operator==(const Trajectory& o) const {
    return obs.size() == o.obs.size() &&
           std::memcmp(obs.data(), o.obs.data(), obs.size() * sizeof(float)) == 0 &&
           reward.size() == o.reward.size() &&
           std::memcmp(reward.data(), o.reward.data(), reward.size() * sizeof(double)) == 0 &&
           terminated == o.terminated && truncated == o.truncated;
  }
};

// A number as it appears in details: 9 significant digits.
std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

// Actions of one env's action space, in a buffer of their own: random ones (Space::sample) and a
// fixed one (index 0, or every element at its lower bound).
class Actions {
 public:
  Actions(const Env& env, Rng rng)
      : space_(env.action_space()), rng_(rng), box_(size_t(space_.numel())) {}
  ActionView random() { return space_.sample(rng_, box_); }
  ActionView fixed() {
    if (space_.kind == Space::Kind::kDiscrete) return 0;
    std::copy(space_.low.begin(), space_.low.end(), box_.begin());
    return std::span<const float>(box_);
  }

 private:
  const Space& space_;
  Rng rng_;
  std::vector<float> box_;
};

// Step the fixed action a few times, resetting ended episodes, so cross-episode state settles.
void prime(Env& env, std::span<float> obs) {
  Actions fixed(env, Rng(0));
  env.reset(std::nullopt, obs);
  for (int i = 0; i < kPrimeSteps; ++i)
    if (env.step(fixed.fixed(), obs).done()) env.reset(std::nullopt, obs);
}

// reset(seed), then `steps` random actions, resetting ended episodes without a seed.
Trajectory run(Env& env, uint64_t seed, int steps, Actions& actions) {
  std::vector<float> obs(env.observation_space().numel());
  prime(env, obs);
  Trajectory tr;
  env.reset(seed, obs);
  tr.obs.insert(tr.obs.end(), obs.begin(), obs.end());
  for (int t = 0; t < steps; ++t) {
    const StepResult r = env.step(actions.random(), obs);
    tr.obs.insert(tr.obs.end(), obs.begin(), obs.end());
    tr.reward.push_back(r.reward);
    tr.terminated.push_back(r.terminated);
    tr.truncated.push_back(r.truncated);
    if (r.done()) env.reset(std::nullopt, obs);
  }
  return tr;
}

// The first element of obs outside the space, or -1.
int first_outside(const Space& space, std::span<const float> obs) {
  const bool boolean = space.dtype == "bool";
  for (size_t i = 0; i < obs.size(); ++i) {
    const float v = obs[i];
    if (!(v >= space.low[i] && v <= space.high[i])) return int(i);
    if (boolean && v != 0.0f && v != 1.0f) return int(i);
  }
  return -1;
}

Outcome check_spaces(const Env& env) {
  Outcome res;
  const Space& a = env.action_space();
  const Space& o = env.observation_space();
  // Actions: Discrete(n > 0), or a float32 Box with finite bounds (so that it can be sampled).
  if (a.kind == Space::Kind::kDiscrete && a.n <= 0) {
    res.detail = "action space " + a.str() + " has no actions";
    return res;
  }
  if (a.kind == Space::Kind::kBox) {
    if (a.dtype != "float32" || a.shape.empty() || a.numel() <= 0) {
      res.detail = "action space " + a.str() + " is not a non-empty float32 Box";
      return res;
    }
    for (int i = 0; i < a.numel(); ++i)
      if (!std::isfinite(a.low[i]) || !std::isfinite(a.high[i]) || a.low[i] > a.high[i]) {
        res.detail = "action bounds at element " + std::to_string(i) + " are [" + num(a.low[i]) +
                     ", " + num(a.high[i]) + "]";
        return res;
      }
  }
  // Observations: a non-empty float32 or bool Box with ordered bounds.
  if (o.kind != Space::Kind::kBox || o.shape.empty() || o.numel() <= 0) {
    res.detail = "observation space " + o.str() + " is not a non-empty Box";
    return res;
  }
  if (o.dtype != "float32" && o.dtype != "bool") {
    res.detail = "observation dtype " + o.dtype + " is not float32 or bool";
    return res;
  }
  for (int d : o.shape)
    if (d <= 0) {
      res.detail = "observation space " + o.str() + " has an extent <= 0";
      return res;
    }
  for (int i = 0; i < o.numel(); ++i) {
    const double lo = o.low[i], hi = o.high[i];
    if (std::isnan(lo) || std::isnan(hi) || lo > hi ||
        (o.dtype == "bool" && (lo != 0.0 || hi != 1.0))) {
      res.detail = "observation bounds at element " + std::to_string(i) + " are [" + num(lo) +
                   ", " + num(hi) + "]";
      return res;
    }
  }
  res.ok = true;
  res.detail = "observation " + o.str() + ", action " + a.str();
  return res;
}

Outcome check_same_seed(Env& env, const CheckOptions& opt) {
  Outcome res;
  Actions a1(env, Rng(opt.seed, Rng::kStreamAgent)), a2(env, Rng(opt.seed, Rng::kStreamAgent));
  const Trajectory t1 = run(env, opt.seed, opt.trajectory_steps, a1);
  const Trajectory t2 = run(env, opt.seed, opt.trajectory_steps, a2);
  res.ok = t1 == t2;
  res.detail = std::to_string(opt.trajectory_steps) + " steps from reset(" +
               std::to_string(opt.seed) + ") " + (res.ok ? "identical" : "differ");
  return res;
}

Outcome check_different_seeds(Env& env, const CheckOptions& opt) {
  Outcome res;
  Actions a1(env, Rng(opt.seed, Rng::kStreamAgent)), a2(env, Rng(opt.seed, Rng::kStreamAgent));
  const Trajectory t1 = run(env, opt.seed, opt.trajectory_steps, a1);
  const Trajectory t2 = run(env, opt.seed + 1, opt.trajectory_steps, a2);
  res.ok = !(t1 == t2);
  res.detail = "reset(" + std::to_string(opt.seed) + ") and reset(" + std::to_string(opt.seed + 1) +
               ") under the same actions " + (res.ok ? "differ" : "give identical trajectories");
  return res;
}

Outcome check_obs_in_space(Env& env, const CheckOptions& opt) {
  Outcome res;
  const Space& space = env.observation_space();
  std::vector<float> obs(space.numel());
  Actions actions(env, Rng(opt.seed + 2, Rng::kStreamAgent));
  env.reset(opt.seed + 2, obs);
  int episodes = 0;
  for (int t = 0; t <= opt.random_steps; ++t) {
    StepResult r;
    if (t > 0) r = env.step(actions.random(), obs);
    const int bad = first_outside(space, obs);
    if (bad >= 0) {
      res.detail = "step " + std::to_string(t) + ": element " + std::to_string(bad) + " = " +
                   num(obs[bad]) + " outside [" + num(space.low[bad]) + ", " +
                   num(space.high[bad]) + "]";
      return res;
    }
    if (!std::isfinite(r.reward)) {
      res.detail = "step " + std::to_string(t) + ": reward " + num(r.reward) + " is not finite";
      return res;
    }
    if (r.done()) {
      ++episodes;
      env.reset(std::nullopt, obs);
    }
  }
  res.ok = true;
  res.detail = std::to_string(opt.random_steps) + " random steps, " + std::to_string(episodes) +
               " episodes ended";
  return res;
}

Outcome check_bad_actions(Env& env, const CheckOptions& opt) {
  Outcome res;
  const Space& space = env.action_space();
  std::vector<float> obs(env.observation_space().numel());
  env.reset(opt.seed, obs);
  // Actions that no env of this action space accepts, each with how it reads in the detail.
  std::vector<float> nan(size_t(space.numel()), std::numeric_limits<float>::quiet_NaN());
  std::vector<float> too_many(size_t(space.numel()) + 1, 0.0f);
  std::vector<std::pair<ActionView, std::string>> bad;
  if (space.kind == Space::Kind::kDiscrete) {
    bad = {{-1, "step(-1)"}, {space.n, "step(" + std::to_string(space.n) + ")"}};
  } else {
    bad = {{std::span<const float>(nan), "a NaN action"},
           {std::span<const float>(too_many),
            "an action of " + std::to_string(too_many.size()) + " floats"},
           {0, "an index action"}};
  }
  for (const auto& [action, name] : bad) {
    try {
      env.step(action, obs);
      res.detail = name + " was accepted";
      return res;
    } catch (const std::invalid_argument&) {
    }
  }
  res.ok = true;
  for (size_t i = 0; i < bad.size(); ++i)
    res.detail += (i == 0 ? "" : i + 1 < bad.size() ? ", " : " and ") + bad[i].second;
  res.detail += " throw";
  return res;
}

Outcome check_step_after_end(Env& env, const CheckOptions& opt) {
  Outcome res;
  std::vector<float> obs(env.observation_space().numel());
  Actions actions(env, Rng(opt.seed + 3, Rng::kStreamAgent));
  env.reset(opt.seed + 3, obs);
  int t = 0;
  StepResult r;
  while (!r.done() && t < opt.max_steps_to_end) {
    r = env.step(actions.random(), obs);
    ++t;
  }
  if (!r.done()) {
    res.detail = "no episode ended within " + std::to_string(opt.max_steps_to_end) + " steps";
    return res;
  }
  try {
    env.step(actions.fixed(), obs);
    res.detail = "step() after the end at step " + std::to_string(t) + " was accepted";
    return res;
  } catch (const std::logic_error& e) {
    if (dynamic_cast<const std::invalid_argument*>(&e)) {
      res.detail = std::string("threw invalid_argument, expected logic_error: ") + e.what();
      return res;
    }
  }
  env.reset(std::nullopt, obs);
  env.step(actions.fixed(), obs);
  res.ok = true;
  res.detail = "episode ended at step " + std::to_string(t) + "; the next step threw";
  return res;
}

Outcome check_state_round_trip(Env& env, const CheckOptions& opt) {
  Outcome res;
  std::vector<float> obs(env.observation_space().numel());
  env.reset(opt.seed, obs);
  std::vector<double> saved;
  try {
    saved = env.state();
  } catch (const std::invalid_argument&) {
    res.ok = true;
    res.skipped = true;
    res.detail = env.id() +
                 " does not expose its internal state (Env::state(), which classic "
                 "control implements), so there is no state to save, set and replay";
    return res;
  }
  // Record a stretch of steps from a saved state.
  Actions actions(env, Rng(opt.seed + 4, Rng::kStreamAgent));
  for (int t = 0; t < kRoundTripWarmup; ++t)
    if (env.step(actions.random(), obs).done()) env.reset(std::nullopt, obs);
  saved = env.state();
  Actions replay = actions;  // the same draws again for the replay
  int steps = 0;
  Trajectory first, second;
  for (int t = 0; t < kRoundTripSteps; ++t) {
    const StepResult r = env.step(actions.random(), obs);
    ++steps;
    first.obs.insert(first.obs.end(), obs.begin(), obs.end());
    first.reward.push_back(r.reward);
    first.terminated.push_back(r.terminated);
    if (r.done()) break;
  }
  // Replay it from another episode with the saved state set.
  env.reset(opt.seed + 1, obs);
  env.set_state(saved);
  for (int t = 0; t < steps; ++t) {
    const StepResult r = env.step(replay.random(), obs);
    second.obs.insert(second.obs.end(), obs.begin(), obs.end());
    second.reward.push_back(r.reward);
    second.terminated.push_back(r.terminated);
  }
  if (!(first == second) || env.state().size() != saved.size()) {
    res.detail = "replaying " + std::to_string(steps) + " steps from a set state differs";
    return res;
  }
  // A wrong length and a NaN are refused, leaving the state as it was.
  env.reset(opt.seed, obs);
  const std::vector<double> before = env.state();
  std::vector<double> longer(saved.size() + 1, 0.0), nan_state = saved;
  nan_state[0] = std::numeric_limits<double>::quiet_NaN();
  for (const auto* bad : {&longer, &nan_state}) {
    try {
      env.set_state(*bad);
      res.detail = bad == &longer ? "a state of the wrong length was accepted"
                                  : "a state with NaN was accepted";
      return res;
    } catch (const std::invalid_argument&) {
    }
  }
  if (env.state() != before) {
    res.detail = "a refused set_state() changed the state";
    return res;
  }
  res.ok = true;
  res.detail = std::to_string(steps) +
               " steps replayed identically; wrong length and NaN "
               "refused";
  return res;
}

Outcome check_render(Env& env, const CheckOptions& opt) {
  Outcome res;
  std::vector<float> obs(env.observation_space().numel());
  Actions fixed(env, Rng(0));
  env.reset(opt.seed, obs);
  const std::string first = env.render();
  env.step(fixed.fixed(), obs);
  const std::string second = env.render();
  res.ok = !first.empty() && !second.empty();
  res.detail =
      res.ok ? std::to_string(first.size()) + " characters" : "render() returned an empty string";
  return res;
}
}  // namespace

std::vector<CheckResult> check_env(Env& env, const CheckOptions& opt) {
  // Later checks step the env, so they run only on well-formed spaces; a throwing check fails.
  const Outcome spaces = check_spaces(env);
  std::vector<CheckResult> out = {
      {"the spaces are well formed", spaces.ok, spaces.detail, spaces.skipped}};
  if (!spaces.ok) return out;
  using Check = Outcome (*)(Env&, const CheckOptions&);
  const std::pair<const char*, Check> checks[] = {
      {"the same seed gives the same trajectory", check_same_seed},
      {"different seeds give different trajectories", check_different_seeds},
      {"observations stay inside the observation space", check_obs_in_space},
      {"actions outside the action space are refused", check_bad_actions},
      {"a step after the end of an episode is refused", check_step_after_end},
      {"the state round-trips and bad states are refused", check_state_round_trip},
      {"render gives a picture", check_render},
  };
  for (const auto& [name, check] : checks) {
    try {
      const Outcome o = check(env, opt);
      out.push_back({name, o.ok, o.detail, o.skipped});
    } catch (const std::exception& e) {
      out.push_back({name, false, std::string("threw: ") + e.what()});
    }
  }
  return out;
}

bool all_ok(std::span<const CheckResult> results) {
  for (const CheckResult& r : results)
    if (!r.ok) return false;
  return true;
}

}  // namespace orthorl::envs
