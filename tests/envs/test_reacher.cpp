// Reacher-v4 (envs/mujoco/reacher.*): the model's figures; the observation layout and each
// reward term of a fixed state and action sequence, computed here by hand from Gymnasium's
// definitions on the state read back from mjData (v4: the reward of the state a step starts
// from); the reset noise, the time limit, the checker's contract; the MuJoCo options
// action_repeat and max_episode_steps; and the golden trace in tests/data/mujoco/.
#include <doctest/doctest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "envs/checker.hpp"
#include "envs/mujoco/reacher.hpp"
#include "envs/registry.hpp"
#include "envs/trace.hpp"
#include "tensor/error.hpp"

namespace envs = orthorl::envs;
using envs::MujocoEnv;
using envs::StepResult;
using orthorl::InputError;

namespace {

int body(const MujocoEnv& env, const char* name) {
  const int id = mj_name2id(&env.model(), mjOBJ_BODY, name);
  REQUIRE(id >= 0);
  return id;
}
int joint(const MujocoEnv& env, const char* name) {
  const int id = mj_name2id(&env.model(), mjOBJ_JOINT, name);
  REQUIRE(id >= 0);
  return id;
}

// fingertip - target as Gymnasium's get_body_com reads it: the bodies' xpos in mjData.
std::vector<double> fingertip_minus_target(const MujocoEnv& env) {
  const double* f = env.data().xpos + 3 * body(env, "fingertip");
  const double* g = env.data().xpos + 3 * body(env, "target");
  return {f[0] - g[0], f[1] - g[1], f[2] - g[2]};
}

double info(const MujocoEnv& env, const std::string& name) {
  for (const envs::InfoItem& item : env.info())
    if (item.name == name) return item.value;
  FAIL("no info entry " << name);
  return 0;
}

// A fixed action sequence: action t, element i = 0.9 sin(0.7 t + 1.3 i) (inside [-1, 1]).
std::vector<float> action_at(int t) {
  std::vector<float> a(2);
  for (int i = 0; i < 2; ++i) a[i] = float(0.9 * std::sin(0.7 * t + 1.3 * i));
  return a;
}

// The golden trace's actions: element i of action t is ((3 t + 5 i) mod 17 - 8) / 8, exact in
// float32 and in decimal (tests/data/mujoco/README.md).
std::vector<float> golden_actions(int steps) {
  std::vector<float> a;
  for (int t = 0; t < steps; ++t)
    for (int i = 0; i < 2; ++i) a.push_back(float((3 * t + 5 * i) % 17 - 8) / 8);
  return a;
}

envs::EnvPtr make_task(const std::string& id, std::vector<std::string> options) {
  return envs::make(id, envs::EnvOptions::parse(options));
}
envs::EnvPtr make_with(std::vector<std::string> options) {
  return make_task("Reacher-v4", std::move(options));
}

}  // namespace

TEST_CASE("Reacher-v4's model has Gymnasium v4's sizes, time step, ranges, gears and spaces") {
  const envs::Reacher env;
  const mjModel& m = env.model();
  CHECK(m.nq == 4);
  CHECK(m.nv == 4);
  CHECK(m.nu == 2);
  CHECK(m.opt.timestep == 0.01);
  CHECK(m.opt.integrator == mjINT_RK4);
  CHECK(env.frame_skip() == 2);
  CHECK(env.dt() == doctest::Approx(0.02).epsilon(1e-12));
  CHECK(env.max_steps() == 50);
  CHECK(env.action_repeat() == 1);
  CHECK(env.observation_space().str() == "Box(11,) float32");
  CHECK(env.action_space().str() == "Box(2,) float32");
  CHECK(env.action_space().bounds_str() == "[-1, 1]");
  // The arm's hinges: armature 1, damping 1, the shoulder free, the elbow within +-3 rad.
  const int j0 = joint(env, "joint0"), j1 = joint(env, "joint1");
  CHECK(m.jnt_limited[j0] == 0);
  CHECK(m.jnt_limited[j1] == 1);
  CHECK(m.jnt_range[2 * j1] == -3.0);
  CHECK(m.jnt_range[2 * j1 + 1] == 3.0);
  for (const int j : {j0, j1}) {
    CHECK(m.dof_armature[m.jnt_dofadr[j]] == 1.0);
    CHECK(m.dof_damping[m.jnt_dofadr[j]] == 1.0);
  }
  // The target's slides: +-0.27, nothing on them, at rest at (0.1, -0.1) = qpos0[2:4].
  for (const char* name : {"target_x", "target_y"}) {
    CAPTURE(name);
    const int j = joint(env, name);
    CHECK(m.jnt_type[j] == mjJNT_SLIDE);
    CHECK(m.jnt_range[2 * j] == -0.27);
    CHECK(m.jnt_range[2 * j + 1] == 0.27);
    CHECK(m.dof_armature[m.jnt_dofadr[j]] == 0.0);
    CHECK(m.dof_damping[m.jnt_dofadr[j]] == 0.0);
  }
  CHECK(m.qpos0[0] == 0.0);
  CHECK(m.qpos0[1] == 0.0);
  CHECK(m.qpos0[2] == 0.1);
  CHECK(m.qpos0[3] == -0.1);
  // Two motors of gear 200; nothing collides.
  for (int a = 0; a < m.nu; ++a) CHECK(m.actuator_gear[6 * a] == 200.0);
  for (int g = 0; g < m.ngeom; ++g) CHECK((m.geom_contype[g] | m.geom_conaffinity[g]) == 0);
}

TEST_CASE("Reacher-v4's links are 0.1 and 0.11 long: the fingertip by hand from the angles") {
  envs::Reacher env;
  std::vector<float> obs(11);
  env.reset(3, obs);
  // After a reset (mj_forward) the derived positions are those of qpos.
  const double* q = env.data().qpos;
  const double* f = env.data().xpos + 3 * body(env, "fingertip");
  const double* g = env.data().xpos + 3 * body(env, "target");
  CHECK(f[0] ==
        doctest::Approx(0.1 * std::cos(q[0]) + 0.11 * std::cos(q[0] + q[1])).epsilon(1e-12));
  CHECK(f[1] ==
        doctest::Approx(0.1 * std::sin(q[0]) + 0.11 * std::sin(q[0] + q[1])).epsilon(1e-12));
  CHECK(f[2] == doctest::Approx(0.01).epsilon(1e-12));
  CHECK(g[0] == doctest::Approx(q[2]).epsilon(1e-12));
  CHECK(g[1] == doctest::Approx(q[3]).epsilon(1e-12));
  CHECK(g[2] == doctest::Approx(0.01).epsilon(1e-12));
}

TEST_CASE("Reacher-v4: reward_dist, reward_ctrl (before the step) and the observation by hand") {
  envs::Reacher env;
  std::vector<float> obs(11);
  env.reset(0, obs);
  // A fixed state: the arm bent, the goal at (0.05, 0.12), the arm turning.
  env.set_state(std::vector<double>{0.3, -0.8, 0.05, 0.12, 0.2, -0.4, 0, 0});
  int differs_after = 0;
  for (int t = 0; t < 50; ++t) {
    CAPTURE(t);
    const std::vector<float> a = action_at(t);
    // v4: both terms from the state the step starts from (xpos as mjData holds it).
    const std::vector<double> v = fingertip_minus_target(env);
    const double reward_dist = -std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    const double reward_ctrl = -(double(a[0]) * double(a[0]) + double(a[1]) * double(a[1]));
    const StepResult r = env.step(std::span<const float>(a), obs);
    CHECK(info(env, "reward_dist") == reward_dist);
    CHECK(info(env, "reward_ctrl") == reward_ctrl);
    CHECK(r.reward == reward_dist + reward_ctrl);
    CHECK(env.info().size() == 2);
    CHECK(!r.terminated);
    CHECK(r.truncated == (t == 49));
    CHECK(!r.unstable);
    // The observation of the state after the step, read back.
    const double* q = env.data().qpos;
    const double* qd = env.data().qvel;
    const std::vector<double> w = fingertip_minus_target(env);
    const std::vector<double> expected = {
        std::cos(q[0]), std::cos(q[1]), std::sin(q[0]), std::sin(q[1]), q[2], q[3],
        qd[0],          qd[1],          w[0],           w[1],           w[2]};
    for (int i = 0; i < 11; ++i) CHECK(obs[i] == float(expected[i]));
    // The goal does not move; the reward is not the distance after the step.
    CHECK(q[2] == 0.05);
    CHECK(q[3] == 0.12);
    differs_after += reward_dist != -std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
  }
  CHECK(differs_after == 50);
}

TEST_CASE("Reacher-v4's reset draws qpos and qvel noise and a goal inside the 0.2 disc") {
  envs::Reacher env;
  std::vector<float> obs(11);
  double widest_goal = 0, widest_angle = 0, widest_speed = 0;
  for (uint64_t seed = 0; seed < 300; ++seed) {
    env.reset(seed, obs);
    const double* q = env.data().qpos;
    const double* qd = env.data().qvel;
    CHECK(std::abs(q[0]) <= 0.1);
    CHECK(std::abs(q[1]) <= 0.1);
    const double goal = std::sqrt(q[2] * q[2] + q[3] * q[3]);
    CHECK(goal < 0.2);
    CHECK(std::abs(qd[0]) <= 0.005);
    CHECK(std::abs(qd[1]) <= 0.005);
    CHECK(qd[2] == 0.0);
    CHECK(qd[3] == 0.0);
    CHECK(obs[4] == float(q[2]));
    CHECK(obs[5] == float(q[3]));
    widest_goal = std::max(widest_goal, goal);
    widest_angle = std::max(widest_angle, std::abs(q[0]));
    widest_speed = std::max(widest_speed, std::abs(qd[1]));
  }
  // The draws fill their ranges, so the bounds above are not met by an empty draw.
  CHECK(widest_goal > 0.19);
  CHECK(widest_angle > 0.09);
  CHECK(widest_speed > 0.0045);
}

TEST_CASE("Reacher-v4 never terminates and is truncated on step 50") {
  envs::Reacher env;
  std::vector<float> obs(11);
  env.reset(4, obs);
  const std::vector<float> a = {1, -1};
  for (int t = 1; t < 50; ++t) REQUIRE(!env.step(std::span<const float>(a), obs).done());
  const StepResult last = env.step(std::span<const float>(a), obs);
  CHECK(last.truncated);
  CHECK(!last.terminated);
  CHECK_THROWS_AS(env.step(std::span<const float>(a), obs), std::logic_error);
}

TEST_CASE("Reacher-v4 passes the env checker: seeding, determinism, spaces, state round trip") {
  envs::Reacher env;
  for (const envs::CheckResult& r : envs::check_env(env)) {
    CHECK_MESSAGE(r.ok, r.name << ": " << r.detail);
    CHECK_MESSAGE(!r.skipped, r.name << ": " << r.detail);
  }
}

TEST_CASE("Reacher-v4 restores a snapshot mid-episode and continues bit for bit") {
  for (const std::vector<std::string>& options :
       {std::vector<std::string>{}, std::vector<std::string>{"action_repeat=3"}}) {
    CAPTURE(options.size());
    envs::EnvPtr env = make_with(options), copy = make_with(options);
    std::vector<float> obs(11), a(11), b(11);
    env->reset(21, obs);
    for (int t = 0; t < 7; ++t) env->step(std::span<const float>(action_at(t)), obs);
    copy->restore(env->snapshot());
    CHECK(copy->snapshot() == env->snapshot());
    int mismatches = 0;
    for (int t = 7; t < 200; ++t) {
      const std::vector<float> act = action_at(t);
      const StepResult ra = env->step(std::span<const float>(act), a);
      const StepResult rb = copy->step(std::span<const float>(act), b);
      mismatches += a != b || ra.reward != rb.reward || ra.truncated != rb.truncated;
      if (ra.done()) env->reset(std::nullopt, a);
      if (rb.done()) copy->reset(std::nullopt, b);
    }
    CHECK(mismatches == 0);
  }
}

TEST_CASE("action_repeat=N is N plain steps in one: rewards and reward terms summed") {
  envs::EnvPtr plain_made = make_with({}), repeated_made = make_with({"action_repeat=3"});
  auto& plain = dynamic_cast<MujocoEnv&>(*plain_made);
  auto& repeated = dynamic_cast<MujocoEnv&>(*repeated_made);
  CHECK(repeated.action_repeat() == 3);
  std::vector<float> obs_p(11), obs_r(11);
  plain.reset(8, obs_p);
  repeated.reset(8, obs_r);
  REQUIRE(obs_p == obs_r);
  for (int t = 0; t < 5; ++t) {
    CAPTURE(t);
    const std::vector<float> a = action_at(t);
    double reward = 0, dist = 0, ctrl = 0;
    for (int k = 0; k < 3; ++k) {
      const StepResult r = plain.step(std::span<const float>(a), obs_p);
      reward = k == 0 ? r.reward : reward + r.reward;
      dist = k == 0 ? info(plain, "reward_dist") : dist + info(plain, "reward_dist");
      ctrl = k == 0 ? info(plain, "reward_ctrl") : ctrl + info(plain, "reward_ctrl");
    }
    const StepResult r = repeated.step(std::span<const float>(a), obs_r);
    CHECK(obs_r == obs_p);
    CHECK(r.reward == reward);
    CHECK(info(repeated, "reward_dist") == dist);
    CHECK(info(repeated, "reward_ctrl") == ctrl);
    CHECK(repeated.steps() == 3 * (t + 1));
    CHECK(repeated.state() == plain.state());
  }
}

TEST_CASE("the time limit counts repeats and a repeat that ends the episode ends the step") {
  // Gymnasium's 50 steps at action_repeat=4: 12 steps of 4, then a last one of 2 repeats.
  envs::EnvPtr made = make_with({"action_repeat=4"});
  auto& env = dynamic_cast<MujocoEnv&>(*made);
  std::vector<float> obs(11);
  env.reset(1, obs);
  const std::vector<float> a = {0.5f, -0.5f};
  int steps = 0;
  StepResult r;
  do {
    r = env.step(std::span<const float>(a), obs);
    ++steps;
  } while (!r.done());
  CHECK(steps == 13);
  CHECK(env.steps() == 50);
  CHECK(r.truncated);
  // Brax's protocol (the paper's table): episode length 1000 at action repeat 4, 250 steps.
  envs::EnvPtr brax = make_with({"action_repeat=4", "max_episode_steps=1000"});
  brax->reset(1, obs);
  steps = 0;
  do {
    r = brax->step(std::span<const float>(a), obs);
    ++steps;
  } while (!r.done());
  CHECK(steps == 250);
  CHECK(dynamic_cast<MujocoEnv&>(*brax).max_steps() == 1000);
  // Every MuJoCo task takes them: HalfCheetah's x_position is the last repeat's.
  envs::EnvPtr cheetah = make_task("HalfCheetah-v4", {"max_episode_steps=10"});
  std::vector<float> cobs(17);
  cheetah->reset(0, cobs);
  const std::vector<float> zero(6, 0.0f);
  for (int t = 1; t < 10; ++t) REQUIRE(!cheetah->step(std::span<const float>(zero), cobs).done());
  CHECK(cheetah->step(std::span<const float>(zero), cobs).truncated);
  envs::EnvPtr cheetah2 = make_task("HalfCheetah-v4", {"action_repeat=2"});
  cheetah2->reset(0, cobs);
  cheetah2->step(std::span<const float>(zero), cobs);
  auto& c2 = dynamic_cast<MujocoEnv&>(*cheetah2);
  CHECK(info(c2, "x_position") == c2.data().qpos[0]);
}

TEST_CASE("the MuJoCo options are checked: unknown keys, bad values, set after a reset") {
  CHECK_THROWS_WITH_AS(make_with({"frame_skip=3"}),
                       "unknown env option 'frame_skip' for Reacher-v4; accepted: action_repeat, "
                       "max_episode_steps",
                       InputError);
  CHECK_THROWS_WITH_AS(make_with({"action_repeat=0"}),
                       "env option action_repeat=0: expected a whole number of repeats >= 1",
                       InputError);
  CHECK_THROWS_WITH_AS(make_with({"max_episode_steps=0"}),
                       "env option max_episode_steps=0: expected a whole number of steps >= 1",
                       InputError);
  CHECK_THROWS_AS(make_with({"action_repeat=2.5"}), InputError);
  CHECK_THROWS_AS(make_with({"action_repeat=four"}), InputError);
  CHECK_THROWS_AS(make_task("Hopper-v4", {"max_episode_steps=-5"}), InputError);
  envs::Reacher env;
  std::vector<float> obs(11);
  env.reset(0, obs);
  CHECK_THROWS_AS(env.set_options({2, 0}), std::logic_error);
}

TEST_CASE("today's build reproduces the golden Reacher-v4 trace in tests/data/mujoco/") {
  // Made by `orthorl env trace` (tests/data/mujoco/README.md); compared on the fields that
  // decide the trajectory, so that fields the trace adds later do not matter.
  std::ifstream in(std::string(ORTHORL_TEST_DATA) + "/mujoco/reacher_v4_seed7.jsonl");
  REQUIRE(in.good());
  std::vector<nlohmann::json> rows;
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) rows.push_back(nlohmann::json::parse(line));
  REQUIRE(rows.size() == 51);  // the reset row and 50 steps, the last truncated
  envs::Reacher env;
  const std::vector<envs::TraceStep> steps = envs::trace(env, {}, golden_actions(50), 7);
  REQUIRE(steps.size() == rows.size());
  for (size_t t = 0; t < rows.size(); ++t) {
    CAPTURE(t);
    const nlohmann::json& j = rows[t];
    const envs::TraceStep& s = steps[t];
    CHECK(j["t"] == s.t);
    CHECK(j["state"].get<std::vector<double>>() == s.state);
    CHECK(j["obs"].get<std::vector<double>>() == std::vector<double>(s.obs.begin(), s.obs.end()));
    CHECK(j["reward"].get<double>() == s.result.reward);
    CHECK(j["terminated"] == s.result.terminated);
    CHECK(j["truncated"] == s.result.truncated);
  }
  CHECK(rows.back()["truncated"] == true);
}
