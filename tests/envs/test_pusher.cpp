// Pusher-v4 (envs/mujoco/pusher.*): the model's figures; the observation layout and every reward
// term of a fixed state and action sequence, computed here by hand from Gymnasium's definitions
// on the state read back from mjData before and after each step; the reset's noise, the time
// limit, the checker's contract, the state and checkpoint round trips, and the committed trace
// of tests/data/mujoco/.
#include <doctest/doctest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "envs/checker.hpp"
#include "envs/mujoco/pusher.hpp"
#include "envs/registry.hpp"
#include "envs/trace.hpp"
#include "envs/vector_env.hpp"
#include "tensor/archive.hpp"
#include "tensor/error.hpp"
#include "tensor/rng.hpp"

namespace envs = orthorl::envs;
using envs::Pusher;
using envs::StepResult;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The info entry named name of the last step.
double info(const Pusher& env, const std::string& name) {
  for (const envs::InfoItem& item : env.info())
    if (item.name == name) return item.value;
  FAIL("no info entry " << name);
  return 0;
}

// xpos of a body by name, as Gymnasium's get_body_com reads it.
std::vector<double> body_xpos(const Pusher& env, const char* name) {
  const int b = mj_name2id(&env.model(), mjOBJ_BODY, name);
  REQUIRE(b >= 0);
  return {env.data().xpos + 3 * b, env.data().xpos + 3 * b + 3};
}

// np.linalg.norm(a - b): the square root of a left-to-right dot of the difference.
double norm_of_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0;
  for (int i = 0; i < 3; ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
  return std::sqrt(s);
}

// A fixed action sequence inside [-2, 2]: action t, element i = 1.8 sin(0.7 t + 1.3 i).
std::vector<float> action_at(int t) {
  std::vector<float> a(7);
  for (int i = 0; i < 7; ++i) a[i] = float(1.8 * std::sin(0.7 * t + 1.3 * i));
  return a;
}

// The committed trace's actions: element i of action t is ((5 t + 3 i) mod 17 - 8) / 4, exact
// in float32 and in decimal (tests/data/mujoco/README.md).
constexpr int kGoldenSteps = 30;
constexpr uint64_t kGoldenSeed = 3;
// The trace's qpos and qvel, set after the reset: the fingers around the object, panning to +y.
const std::vector<double> kGoldenState = {0, 0.4, 0, 0, 0, 0, 0, -0.55, 0.399, 0, 0,   // qpos
                                          1, 0,   0, 0, 0, 0, 0, 0,     0,     0, 0};  // qvel
std::vector<float> golden_actions() {
  std::vector<float> a;
  for (int t = 0; t < kGoldenSteps; ++t)
    for (int i = 0; i < 7; ++i) a.push_back(float((5 * t + 3 * i) % 17 - 8) / 4);
  return a;
}

}  // namespace

TEST_CASE("Pusher-v4's model has Gymnasium v4's sizes, options, joints, masses and spaces") {
  const Pusher env;
  const mjModel& m = env.model();
  CHECK(m.nq == 11);
  CHECK(m.nv == 11);
  CHECK(m.nu == 7);
  CHECK(m.opt.timestep == 0.01);
  CHECK(m.opt.integrator == mjINT_EULER);
  CHECK(m.opt.iterations == 20);
  for (int i = 0; i < 3; ++i) CHECK(m.opt.gravity[i] == 0);
  CHECK(env.frame_skip() == 5);
  CHECK(env.dt() == doctest::Approx(0.05).epsilon(1e-12));
  CHECK(env.observation_space().str() == "Box(23,) float32");
  CHECK(env.action_space().str() == "Box(7,) float32");
  CHECK(env.action_space().bounds_str() == "[-2, 2]");
  // The joints in qpos order with their ranges and damping; armature 0.04 on all; qpos0 = 0.
  struct Joint {
    const char* name;
    double low, high, damping;
  };
  const Joint joints[] = {{"r_shoulder_pan_joint", -2.2854, 1.714602, 1.0},
                          {"r_shoulder_lift_joint", -0.5236, 1.3963, 1.0},
                          {"r_upper_arm_roll_joint", -1.5, 1.7, 0.1},
                          {"r_elbow_flex_joint", -2.3213, 0, 0.1},
                          {"r_forearm_roll_joint", -1.5, 1.5, 0.1},
                          {"r_wrist_flex_joint", -1.094, 0, 0.1},
                          {"r_wrist_roll_joint", -1.5, 1.5, 0.1},
                          {"obj_slidey", -10.3213, 10.3, 0.5},
                          {"obj_slidex", -10.3213, 10.3, 0.5},
                          {"goal_slidey", -10.3213, 10.3, 0.5},
                          {"goal_slidex", -10.3213, 10.3, 0.5}};
  for (int j = 0; j < m.njnt; ++j) {
    CAPTURE(j);
    CHECK(std::string(mj_id2name(&m, mjOBJ_JOINT, j)) == joints[j].name);
    CHECK(m.jnt_qposadr[j] == j);
    CHECK(m.jnt_type[j] == (j < 7 ? mjJNT_HINGE : mjJNT_SLIDE));
    CHECK(m.jnt_limited[j] == 1);
    CHECK(m.jnt_range[2 * j] == joints[j].low);
    CHECK(m.jnt_range[2 * j + 1] == joints[j].high);
    CHECK(m.dof_damping[j] == joints[j].damping);
    CHECK(m.dof_armature[j] == 0.04);
    CHECK(m.qpos0[j] == 0);
  }
  // Motors of gear 1 on the seven arm joints, force clamped by ctrl in [-2, 2].
  for (int a = 0; a < m.nu; ++a) {
    CHECK(m.actuator_trnid[2 * a] == a);
    CHECK(m.actuator_gear[6 * a] == 1);
    CHECK(m.actuator_ctrllimited[a] == 1);
  }
  // Masses from the geoms: the upper arm's capsule (radius 0.06, length 0.4) at density 300,
  // and v4's object, a sphere and a cylinder of radius and half-height 0.05 at density 1e-5.
  const auto mass = [&](const char* body) { return m.body_mass[mj_name2id(&m, mjOBJ_BODY, body)]; };
  const double r = 0.06, pi = 3.141592653589793;
  CHECK(mass("r_upper_arm_link") ==
        doctest::Approx(300 * (pi * r * r * 0.4 + 4.0 / 3 * pi * r * r * r)));
  const double ro = 0.05;
  CHECK(mass("object") ==
        doctest::Approx(1e-5 * (4.0 / 3 * pi * ro * ro * ro + pi * ro * ro * 0.1)));
  CHECK(mass("goal") == doctest::Approx(1e-5 * pi * 0.08 * 0.08 * 0.002));
}

TEST_CASE("Pusher-v4: reward_dist, reward_ctrl, reward_near and the observation match by hand") {
  Pusher env;
  std::vector<float> obs(23);
  env.reset(0, obs);
  // A fixed state: the shoulder lowered to the table, the object between the fingers, and the
  // arm panning towards +y, so that the fingers push the object from the first step.
  const std::vector<double> state = {0, 0.4, 0,   0,    0,   0, 0,    -0.55, 0.399, 0, 0,   // qpos
                                     1, 0,   0.1, -0.1, 0.2, 0, -0.2, 0,     0,     0, 0};  // qvel
  env.set_state(state);
  int moved_during_step = 0;
  for (int t = 0; t < 60; ++t) {
    CAPTURE(t);
    const std::vector<float> a = action_at(t);
    // v4: the distances of the positions held before the step.
    const std::vector<double> tips = body_xpos(env, "tips_arm"), object = body_xpos(env, "object"),
                              goal = body_xpos(env, "goal");
    const double reward_near = -norm_of_difference(object, tips);
    const double reward_dist = -norm_of_difference(object, goal);
    double sum_sq = 0;  // np.square(a).sum(): left to right below 8 elements
    for (const float x : a) sum_sq += double(x) * double(x);
    const double reward_ctrl = -sum_sq;
    const StepResult r = env.step(std::span<const float>(a), obs);
    CHECK(info(env, "reward_dist") == reward_dist);
    CHECK(info(env, "reward_ctrl") == reward_ctrl);
    CHECK(info(env, "reward_near") == reward_near);
    CHECK(env.info().size() == 3);
    CHECK(r.reward == reward_dist + 0.1 * reward_ctrl + 0.5 * reward_near);
    CHECK(!r.terminated);
    CHECK(!r.truncated);
    CHECK(!r.unstable);
    // The observation: qpos[0:7], qvel[0:7], then tips_arm, object and goal, read back.
    const mjData& d = env.data();
    for (int i = 0; i < 7; ++i) CHECK(obs[i] == float(d.qpos[i]));
    for (int i = 0; i < 7; ++i) CHECK(obs[7 + i] == float(d.qvel[i]));
    const std::vector<double> after[] = {body_xpos(env, "tips_arm"), body_xpos(env, "object"),
                                         body_xpos(env, "goal")};
    for (int b = 0; b < 3; ++b)
      for (int c = 0; c < 3; ++c) CHECK(obs[14 + 3 * b + c] == float(after[b][c]));
    // The reward is not the one of the positions after the step.
    moved_during_step += -norm_of_difference(after[1], after[0]) != reward_near;
  }
  CHECK(moved_during_step == 60);
  // The arm pushed the object: it left its start, and the goal stayed at (0, 0).
  CHECK(std::hypot(env.data().qpos[7] + 0.55, env.data().qpos[8] - 0.399) > 0.01);
  CHECK(env.data().qpos[9] == 0);
  CHECK(env.data().qpos[10] == 0);
}

TEST_CASE(
    "Pusher-v4's reset puts the arm at qpos0 and the object by rejection, away from the goal") {
  Pusher env;
  std::vector<float> obs(23);
  double y_min = 0, x_min = 0, x_max = 0, v_max = 0;
  for (uint64_t seed = 0; seed < 300; ++seed) {
    CAPTURE(seed);
    env.reset(seed, obs);
    const mjData& d = env.data();
    for (int i = 0; i < 7; ++i) CHECK(d.qpos[i] == 0);
    const double y = d.qpos[7], x = d.qpos[8];
    CHECK(-0.3 <= y);
    CHECK(y < 0);
    CHECK(-0.2 <= x);
    CHECK(x < 0.2);
    CHECK(std::sqrt(y * y + x * x) > 0.17);
    CHECK(d.qpos[9] == 0);
    CHECK(d.qpos[10] == 0);
    for (int i = 0; i < 7; ++i) CHECK(std::abs(d.qvel[i]) <= 0.005);
    for (int i = 7; i < 11; ++i) CHECK(d.qvel[i] == 0);
    // The first observation is of the state after mj_forward: the object's body moved by its
    // slides, the goal where the model puts it.
    CHECK(obs[17] == doctest::Approx(0.45 + x).epsilon(1e-6));
    CHECK(obs[18] == doctest::Approx(-0.05 + y).epsilon(1e-6));
    CHECK(obs[19] == float(-0.275));
    CHECK(obs[20] == float(0.45));
    CHECK(obs[21] == float(-0.05));
    CHECK(obs[22] == float(-0.323));
    y_min = std::min(y_min, y);
    x_min = std::min(x_min, x);
    x_max = std::max(x_max, x);
    for (int i = 0; i < 7; ++i) v_max = std::max(v_max, std::abs(d.qvel[i]));
  }
  // The draws spread over their ranges.
  CHECK(y_min < -0.28);
  CHECK(x_min < -0.18);
  CHECK(x_max > 0.18);
  CHECK(v_max > 0.0045);
}

TEST_CASE("Pusher-v4 never terminates and is truncated on step 100") {
  Pusher env;
  std::vector<float> obs(23);
  env.reset(4, obs);
  const std::vector<float> a = {2, -2, 2, -2, 2, -2, 2};
  for (int t = 1; t < 100; ++t) REQUIRE(!env.step(std::span<const float>(a), obs).done());
  const StepResult last = env.step(std::span<const float>(a), obs);
  CHECK(last.truncated);
  CHECK(!last.terminated);
  CHECK(env.steps() == 100);
  CHECK_THROWS_AS(env.step(std::span<const float>(a), obs), std::logic_error);
}

TEST_CASE("Pusher-v4 passes the env checker: seeding, determinism, bounds, state round trip") {
  envs::EnvPtr env = envs::make("Pusher-v4");
  for (const envs::CheckResult& r : envs::check_env(*env)) {
    CAPTURE(r.name);
    CHECK_MESSAGE(r.ok, r.detail);
    CHECK(!r.skipped);
  }
}

TEST_CASE("a Pusher-v4 vector env gives the same bytes on 1 and 2 threads across resets") {
  const auto factory = [] { return envs::make("Pusher-v4"); };
  envs::VectorEnv one(4, factory, 1), two(4, factory, 2, std::chrono::nanoseconds(0));
  one.reset(9);
  two.reset(9);
  orthorl::Rng rng(9, orthorl::Rng::kStreamAgent);
  const envs::Space& space = one.action_space();
  std::vector<float> actions(4 * 7);
  int mismatches = 0, ended = 0;
  for (int t = 0; t < 250; ++t) {
    for (int i = 0; i < 4; ++i) space.sample(rng, std::span<float>(actions).subspan(i * 7, 7));
    one.step(std::span<const float>(actions));
    two.step(std::span<const float>(actions));
    mismatches += !std::equal(one.obs().begin(), one.obs().end(), two.obs().begin()) ||
                  !std::equal(one.rewards().begin(), one.rewards().end(), two.rewards().begin());
    for (int i = 0; i < 4; ++i) ended += one.done(i);
  }
  CHECK(mismatches == 0);
  CHECK(ended == 8);  // every copy truncated on steps 100 and 200
}

TEST_CASE("a Pusher-v4 state holds the body positions the next reward reads") {
  Pusher env, other;
  std::vector<float> obs(23), obs2(23);
  env.reset(8, obs);
  for (int t = 0; t < 12; ++t) env.step(std::span<const float>(action_at(t)), obs);
  const std::vector<double> s = env.state();
  REQUIRE(s.size() == 11 + 22 + 9);
  CHECK(std::vector<double>(s.end() - 9, s.end() - 6) == body_xpos(env, "tips_arm"));
  // The full state continues the same rewards; qpos, qvel and the warm start alone take the
  // positions of mj_forward (Gymnasium's set_state) and give another first reward.
  other.reset(9, obs2);
  other.set_state(s);
  CHECK(other.state() == s);
  const std::vector<float> a = action_at(12);
  const StepResult r = env.step(std::span<const float>(a), obs);
  const StepResult r2 = other.step(std::span<const float>(a), obs2);
  CHECK(r.reward == r2.reward);
  CHECK(obs == obs2);
  other.set_state(std::span<const double>(s).first(33));
  CHECK(other.step(std::span<const float>(a), obs2).reward != r.reward);
  // Another length, or a position that is not finite, is refused before anything changes.
  const std::vector<double> before = other.state();
  CHECK_THROWS_WITH_AS(other.set_state(std::vector<double>(5, 0.0)),
                       "Pusher-v4: state has 5 values, expected 22 (qpos, qvel) or 33 (qpos, "
                       "qvel, qacc_warmstart) or 42 (qpos, qvel, qacc_warmstart, the lagged "
                       "body positions)",
                       std::invalid_argument);
  std::vector<double> bad = s;
  bad[40] = kNaN;
  CHECK_THROWS_WITH_AS(other.set_state(bad),
                       "Pusher-v4: state value 40 is nan; a state must be finite",
                       std::invalid_argument);
  CHECK(other.state() == before);
}

TEST_CASE("a Pusher-v4 checkpoint holds the body positions and continues bit for bit") {
  Pusher env, copy;
  std::vector<float> obs(23), obs2(23);
  env.reset(10, obs);
  for (int t = 0; t < 37; ++t) env.step(std::span<const float>(action_at(t)), obs);
  const std::string snap = env.snapshot();
  std::vector<std::string> names;
  for (const auto& [name, bytes] : orthorl::Archive::reader(snap, "snapshot").entries())
    names.push_back(name);
  REQUIRE(!names.empty());
  CHECK(names.back() == "lagged_xpos");
  copy.restore(snap);
  CHECK(copy.snapshot() == snap);
  for (int t = 37; t < 100; ++t) {
    CAPTURE(t);
    const std::vector<float> a = action_at(t);
    const StepResult r = env.step(std::span<const float>(a), obs);
    const StepResult r2 = copy.step(std::span<const float>(a), obs2);
    REQUIRE(r.reward == r2.reward);
    REQUIRE(obs == obs2);
    REQUIRE(r.truncated == r2.truncated);
  }
  // A checkpoint of another task is refused, and leaves the env as it was.
  const std::string before = copy.snapshot();
  CHECK_THROWS_AS(copy.restore(envs::make("HalfCheetah-v4")->snapshot()), orthorl::RunError);
  CHECK(copy.snapshot() == before);
}

TEST_CASE("today's build reproduces the committed Pusher-v4 trace (tests/data/mujoco)") {
  // The trace's fields that the step semantics decide; any other field a line holds is not read.
  std::ifstream in(std::string(ORTHORL_TEST_DATA) + "/mujoco/pusher_v4_trace.jsonl");
  REQUIRE_MESSAGE(in.good(), "cannot open tests/data/mujoco/pusher_v4_trace.jsonl");
  std::vector<nlohmann::json> want;
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) want.push_back(nlohmann::json::parse(line));
  Pusher env;
  const std::vector<float> actions = golden_actions();
  const std::vector<envs::TraceStep> steps = envs::trace(env, kGoldenState, actions, kGoldenSeed);
  REQUIRE(want.size() == size_t(kGoldenSteps + 1));
  REQUIRE(steps.size() == want.size());
  for (size_t t = 0; t < steps.size(); ++t) {
    CAPTURE(t);
    const nlohmann::json got = nlohmann::json::parse(envs::to_json(steps[t]));
    for (const char* field : {"t", "obs", "reward", "terminated", "truncated", "state"}) {
      CAPTURE(field);
      REQUIRE(want[t].contains(field));
      CHECK(got.at(field) == want[t].at(field));
    }
  }
}
