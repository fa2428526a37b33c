// envs/mujoco/mujoco_env.hpp: MuJoCo's instability as a flagged truncation, refused actions,
// the state and the checkpoint, and a vector env's bytes at 1 and 2 threads.
#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "envs/mujoco/half_cheetah.hpp"
#include "envs/mujoco/hopper.hpp"
#include "envs/registry.hpp"
#include "envs/vector_env.hpp"
#include "tensor/archive.hpp"
#include "tensor/error.hpp"
#include "tensor/rng.hpp"

namespace envs = orthorl::envs;
using envs::MujocoEnv;
using envs::StepResult;
using orthorl::Archive;
using orthorl::Rng;
using orthorl::RunError;

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
const char* const kTasks[] = {"HalfCheetah-v4", "Hopper-v4", "Walker2d-v4"};

// An env of id, reset with seed and stepped `steps` zero actions.
envs::EnvPtr stepped(const std::string& id, uint64_t seed, int steps, std::vector<float>& obs) {
  envs::EnvPtr env = envs::make(id);
  obs.assign(env->observation_space().numel(), 0);
  env->reset(seed, obs);
  const std::vector<float> zero(env->action_space().numel(), 0);
  for (int t = 0; t < steps; ++t) env->step(std::span<const float>(zero), obs);
  return env;
}

// One step that MuJoCo finds unstable: truncated, flagged, reward and info 0, the observation
// the one before the step; the episode is over and a reset starts a sound one.
void check_unstable_step(MujocoEnv& env, std::vector<float>& obs, std::span<const float> action) {
  const std::vector<float> before = obs;
  const StepResult r = env.step(action, obs);
  CHECK(r.unstable);
  CHECK(r.truncated);
  CHECK(!r.terminated);
  CHECK(r.reward == 0);
  CHECK(env.info().empty());
  CHECK(obs == before);
  CHECK_THROWS_AS(env.step(action, obs), std::logic_error);
  env.reset(std::nullopt, obs);
  const StepResult next = env.step(action, obs);
  CHECK(!next.unstable);
  CHECK(!next.truncated);
}
}  // namespace

TEST_CASE("a NaN velocity injected into MuJoCo's state ends the episode truncated and flagged") {
  for (const char* id : kTasks) {
    CAPTURE(id);
    std::vector<float> obs;
    envs::EnvPtr made = stepped(id, 1, 10, obs);
    auto& env = dynamic_cast<MujocoEnv&>(*made);
    env.data().qvel[env.model().nv - 1] = kNaN;
    check_unstable_step(env, obs, std::vector<float>(env.model().nu, 0.5f));
  }
}

TEST_CASE("a NaN position and a huge velocity set as the state end the episode flagged too") {
  std::vector<float> obs;
  envs::EnvPtr made = stepped("Hopper-v4", 2, 5, obs);
  auto& env = dynamic_cast<MujocoEnv&>(*made);
  env.data().qpos[3] = kNaN;
  check_unstable_step(env, obs, std::vector<float>(3, 0.0f));
  // A finite state above MuJoCo's 1e10 bound passes set_state and fails in the step.
  std::vector<double> s = env.state();
  s[env.model().nq] = 1e11;  // qvel[0]
  env.set_state(s);
  check_unstable_step(env, obs, std::vector<float>(3, 0.0f));
}

TEST_CASE("a huge action is clamped by MuJoCo inside the step: no instability, charged raw") {
  // MuJoCo 2.2.2 clamps a ctrllimited actuator's control before its bad-value test, so even
  // 1e30 drives the motor at its bound; the ctrl cost charges the raw action (Gymnasium v4).
  std::vector<float> obs_a, obs_b;
  envs::EnvPtr a = stepped("HalfCheetah-v4", 4, 3, obs_a), b = stepped("HalfCheetah-v4", 4, 3, obs_b);
  const std::vector<float> huge(6, 1e30f), bound(6, 1.0f);
  const StepResult ra = a->step(std::span<const float>(huge), obs_a);
  const StepResult rb = b->step(std::span<const float>(bound), obs_b);
  CHECK(!ra.unstable);
  CHECK(!ra.done());
  CHECK(obs_a == obs_b);
  const double run = dynamic_cast<MujocoEnv&>(*a).info()[2].value;
  double squares = 0;
  for (const float x : huge) squares += double(x) * double(x);
  CHECK(ra.reward == run - 0.1 * squares);
  CHECK(std::isfinite(ra.reward));
  CHECK(rb.reward > ra.reward);
}

TEST_CASE("a MuJoCo action of the wrong size or with NaN is refused naming the env and action") {
  std::vector<float> obs;
  envs::EnvPtr env = stepped("HalfCheetah-v4", 0, 2, obs);
  const std::string state = env->snapshot();
  CHECK_THROWS_WITH_AS(env->step(std::span<const float>(std::vector<float>{1, 2}), obs),
                       "HalfCheetah-v4: action [1, 2] refused: an action of 2 floats for "
                       "Box(6,) float32; expected 6",
                       std::invalid_argument);
  const std::vector<float> nan_action = {0, 0, std::numeric_limits<float>::quiet_NaN(), 0, 0, 0};
  CHECK_THROWS_WITH_AS(env->step(std::span<const float>(nan_action), obs),
                       "HalfCheetah-v4: action [0, 0, nan, 0, 0, 0] refused: action element 2 = "
                       "nan is not finite; bounds [-1, 1]",
                       std::invalid_argument);
  CHECK_THROWS_AS(env->step(3, obs), std::invalid_argument);
  CHECK(env->snapshot() == state);  // nothing moved
}

TEST_CASE("a MuJoCo state is qpos, qvel and the warm start; qpos and qvel alone also set it") {
  std::vector<float> obs;
  envs::EnvPtr made = stepped("Walker2d-v4", 6, 30, obs);
  auto& env = dynamic_cast<MujocoEnv&>(*made);
  const int nq = env.model().nq, nv = env.model().nv;
  const std::vector<double> s = env.state();
  REQUIRE(int(s.size()) == nq + 2 * nv);
  CHECK(std::memcmp(s.data() + nq + nv, env.data().qacc_warmstart, nv * sizeof(double)) == 0);
  // qpos and qvel alone: the same state whatever the warm start was (mj_forward's from zero).
  const std::span<const double> short_state = std::span<const double>(s).first(nq + nv);
  env.set_state(short_state);
  const std::vector<double> first = env.state();
  CHECK(std::vector<double>(first.begin(), first.begin() + nq + nv) ==
        std::vector<double>(short_state.begin(), short_state.end()));
  std::vector<double> other = s;
  for (int i = 0; i < nv; ++i) other[nq + nv + i] = 1.0 + i;
  env.set_state(other);
  CHECK(env.state() == other);  // a full state keeps its warm start
  env.set_state(short_state);
  CHECK(env.state() == first);
  CHECK_THROWS_WITH_AS(env.set_state(std::vector<double>(5, 0.0)),
                       "Walker2d-v4: state has 5 values, expected 18 (qpos, qvel) or 27 (qpos, "
                       "qvel, qacc_warmstart)",
                       std::invalid_argument);
}

TEST_CASE("a MuJoCo checkpoint names its fields and refuses another task's or a bad one") {
  std::vector<float> obs;
  envs::EnvPtr cheetah = stepped("HalfCheetah-v4", 7, 20, obs);
  std::vector<std::string> names;
  for (const auto& [name, bytes] :
       Archive::reader(cheetah->snapshot(), "snapshot").entries())
    names.push_back(name);
  CHECK(names == std::vector<std::string>{"id", "qpos", "qvel", "act", "qacc_warmstart", "time",
                                          "rng/s", "rng/spare", "rng/has_spare", "t", "started",
                                          "ended"});
  std::vector<float> hobs;
  envs::EnvPtr hopper = stepped("Hopper-v4", 7, 20, hobs);
  const std::string before = cheetah->snapshot();
  CHECK_THROWS_AS(cheetah->restore(hopper->snapshot()), RunError);
  CHECK(cheetah->snapshot() == before);
  // A NaN in qvel is refused by name.
  Archive w = Archive::writer();
  std::vector<double> qpos(9, 0.0), qvel(9, 0.0), act, warm(9, 0.0);
  qvel[4] = kNaN;
  Rng rng(1);
  w("id", std::string("HalfCheetah-v4"))("qpos", qpos)("qvel", qvel)("act", act);
  w("qacc_warmstart", warm)("time", 0.5)("rng", rng)("t", 10)("started", true)("ended", false);
  CHECK_THROWS_WITH_AS(cheetah->restore(w.bytes()),
                       doctest::Contains("field 'qvel': value 4 is nan; a state is finite"),
                       RunError);
  CHECK(cheetah->snapshot() == before);
}

TEST_CASE("a MuJoCo vector env reports a copy's unstable step, ended, with its final observation") {
  const auto factory = [] { return envs::make("HalfCheetah-v4"); };
  envs::VectorEnv v(2, factory, 1);
  v.reset(4);
  const std::vector<float> zeros(12, 0.0f), before(v.obs().begin() + 17, v.obs().end());
  dynamic_cast<MujocoEnv&>(v.env(1)).data().qvel[0] = kNaN;
  v.step(std::span<const float>(zeros));
  CHECK(v.unstable()[0] == 0);
  CHECK(v.unstable()[1] == 1);
  CHECK(v.truncated()[1] == 1);
  CHECK(v.rewards()[1] == 0);
  // Its final observation is the one before the step, not the state MuJoCo reset to.
  CHECK(std::equal(before.begin(), before.end(), v.final_obs().begin() + 17));
  // The copy was reset; its next step is sound, and the flag is the last step's only.
  v.step(std::span<const float>(zeros));
  CHECK(v.unstable()[1] == 0);
  CHECK(v.done(1) == false);
}

TEST_CASE("a MuJoCo vector env gives the same bytes on 1 and 2 threads") {
  for (const char* id : kTasks) {
    CAPTURE(id);
    const auto factory = [id] { return envs::make(id); };
    envs::VectorEnv one(4, factory, 1), two(4, factory, 2, std::chrono::nanoseconds(0));
    one.reset(9);
    two.reset(9);
    Rng rng(9, Rng::kStreamAgent);
    const envs::Space& space = one.action_space();
    const int a = space.numel();
    std::vector<float> actions(4 * a);
    int mismatches = 0, ended = 0;
    for (int t = 0; t < 300; ++t) {
      for (int i = 0; i < 4; ++i) space.sample(rng, std::span<float>(actions).subspan(i * a, a));
      one.step(std::span<const float>(actions));
      two.step(std::span<const float>(actions));
      mismatches += !std::equal(one.obs().begin(), one.obs().end(), two.obs().begin()) ||
                    !std::equal(one.rewards().begin(), one.rewards().end(), two.rewards().begin());
      for (int i = 0; i < 4; ++i) ended += one.done(i);
    }
    CHECK(mismatches == 0);
    CHECK(std::memcmp(one.final_obs().data(), two.final_obs().data(),
                      one.final_obs().size() * sizeof(float)) == 0);
    if (std::string(id) != "HalfCheetah-v4") CHECK(ended > 0);  // episodes ended and reset
  }
}
