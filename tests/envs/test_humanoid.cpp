// Humanoid-v4 (envs/mujoco/humanoid.hpp): the model's figures, the observation layout and each
// reward term of a fixed state and action sequence computed here by hand from Gymnasium's
// definitions on the state read back from mjData, the reset noise, the time limit, the
// checker's contract tests, and the golden trace in tests/data/mujoco/.
#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include "envs/checker.hpp"
#include "envs/mujoco/humanoid.hpp"
#include "envs/registry.hpp"
#include "envs/trace.hpp"
#include "envs/vector_env.hpp"
#include "tensor/rng.hpp"

namespace envs = orthorl::envs;
using envs::Humanoid;
using envs::StepResult;
using orthorl::Rng;

namespace {

constexpr int kNq = 24, kNv = 23, kNu = 17, kNbody = 14, kObs = 376;

// The info entry named name of the last step.
double info(const Humanoid& env, const std::string& name) {
  for (const envs::InfoItem& item : env.info())
    if (item.name == name) return item.value;
  FAIL("no info entry " << name);
  return 0;
}

// np.sum of a contiguous float64 array of 8 to 128 values: eight partial sums over the largest
// multiple of 8 (element i into partial i mod 8), the partials paired as ((0+1)+(2+3))+((4+5)+
// (6+7)), then the remaining elements one by one.
double pairwise_sum(const std::vector<double>& a) {
  REQUIRE(a.size() >= 8);
  REQUIRE(a.size() <= 128);
  const size_t whole = a.size() - a.size() % 8;
  std::array<double, 8> partial{};
  for (size_t i = 0; i < whole; ++i) partial[i % 8] = i < 8 ? a[i] : partial[i % 8] + a[i];
  double s = ((partial[0] + partial[1]) + (partial[2] + partial[3])) +
             ((partial[4] + partial[5]) + (partial[6] + partial[7]));
  for (size_t i = whole; i < a.size(); ++i) s += a[i];
  return s;
}

// Gymnasium's mass_center: (np.sum(mass * xipos, axis=0) / np.sum(mass))[0:2], the axis-0 sum
// adding the bodies in order, on the model and data as they are now.
std::array<double, 2> mass_center_by_hand(const Humanoid& env) {
  const mjModel& m = env.model();
  const mjData& d = env.data();
  std::vector<double> mass(m.body_mass, m.body_mass + m.nbody);
  std::array<double, 2> weighted{0, 0};
  for (int b = 0; b < m.nbody; ++b)
    for (int c = 0; c < 2; ++c) weighted[c] = weighted[c] + mass[b] * d.xipos[3 * b + c];
  const double total = pairwise_sum(mass);
  return {weighted[0] / total, weighted[1] / total};
}

// The 376 observation values from mjData, block after block, as float32.
void check_obs(const Humanoid& env, const std::vector<float>& obs) {
  const mjData& d = env.data();
  REQUIRE(obs.size() == size_t(kObs));
  struct Block {
    const char* name;
    const mjtNum* values;
    int n;
  };
  const Block blocks[] = {
      {"qpos[2:]", d.qpos + 2, kNq - 2},       {"qvel", d.qvel, kNv},
      {"cinert", d.cinert, 10 * kNbody},       {"cvel", d.cvel, 6 * kNbody},
      {"qfrc_actuator", d.qfrc_actuator, kNv}, {"cfrc_ext", d.cfrc_ext, 6 * kNbody}};
  size_t j = 0;
  for (const Block& b : blocks) {
    CAPTURE(b.name);
    int mismatches = 0;
    for (int i = 0; i < b.n; ++i) mismatches += obs[j++] != float(b.values[i]);
    CHECK(mismatches == 0);
  }
  CHECK(j == obs.size());
}

// A fixed action sequence: action t, element i = 0.4 sin(0.7 t + 1.3 i) (inside [-0.4, 0.4]).
std::vector<float> action_at(int t) {
  std::vector<float> a(kNu);
  for (int i = 0; i < kNu; ++i) a[i] = float(0.4 * std::sin(0.7 * t + 1.3 * i));
  return a;
}

// A fixed state: qpos0 with the root raised by dz and an offset per hinge, a velocity per dof.
std::vector<double> fixed_state(const Humanoid& env, double dz) {
  std::vector<double> s(env.model().qpos0, env.model().qpos0 + kNq);
  s[2] += dz;
  for (int i = 7; i < kNq; ++i) s[i] += 0.03 * ((i % 3) - 1);
  for (int i = 0; i < kNv; ++i) s.push_back(0.05 * ((i % 5) - 2));
  return s;
}

// Steps the env with actions (scaled by gain) until the episode ends or `limit` steps, checking
// every term by hand. Returns the steps taken, whether it terminated, and the largest sum of
// squared contact forces seen.
struct Walk {
  int steps = 0;
  bool terminated = false;
  double max_contact = 0;
};
Walk walk_by_hand(Humanoid& env, double gain, int limit) {
  std::vector<float> obs(kObs);
  Walk w;
  const double dt = env.model().opt.timestep * 5;  // timestep x frame_skip
  for (int t = 0; t < limit; ++t) {
    CAPTURE(t);
    std::vector<float> a = action_at(t);
    for (float& x : a) x = float(gain * x);
    const std::array<double, 2> before = mass_center_by_hand(env);
    const StepResult r = env.step(std::span<const float>(a), obs);
    const mjData& d = env.data();
    const std::array<double, 2> after = mass_center_by_hand(env);
    const double x_velocity = (after[0] - before[0]) / dt;
    const double y_velocity = (after[1] - before[1]) / dt;
    std::vector<double> ctrl_sq;
    for (int i = 0; i < kNu; ++i) ctrl_sq.push_back(d.ctrl[i] * d.ctrl[i]);
    const double ctrl_cost = 0.1 * pairwise_sum(ctrl_sq);
    const double forward = 1.25 * x_velocity;
    // ctrl is the raw action, the cost charges it unclipped.
    for (int i = 0; i < kNu; ++i) CHECK(d.ctrl[i] == double(a[i]));
    CHECK(info(env, "reward_linvel") == forward);
    CHECK(info(env, "reward_quadctrl") == -ctrl_cost);
    CHECK(info(env, "reward_alive") == 5.0);  // v4: paid on the terminating step too
    CHECK(info(env, "x_position") == after[0]);
    CHECK(info(env, "y_position") == after[1]);
    CHECK(info(env, "distance_from_origin") ==
          std::sqrt(after[0] * after[0] + after[1] * after[1]));
    CHECK(info(env, "x_velocity") == x_velocity);
    CHECK(info(env, "y_velocity") == y_velocity);
    CHECK(info(env, "forward_reward") == forward);
    // Gymnasium's nine entries, in its order.
    std::vector<std::string> names;
    for (const envs::InfoItem& item : env.info()) names.emplace_back(item.name);
    CHECK(names == std::vector<std::string>{"reward_linvel", "reward_quadctrl", "reward_alive",
                                            "x_position", "y_position", "distance_from_origin",
                                            "x_velocity", "y_velocity", "forward_reward"});
    // v4: no contact cost in the reward.
    CHECK(r.reward == (forward + 5.0) - ctrl_cost);
    CHECK(r.terminated == !(1.0 < d.qpos[2] && d.qpos[2] < 2.0));
    CHECK(!r.unstable);
    CHECK(!r.truncated);
    check_obs(env, obs);
    double contact = 0;
    for (int i = 0; i < 6 * kNbody; ++i) contact += d.cfrc_ext[i] * d.cfrc_ext[i];
    w.max_contact = std::max(w.max_contact, contact);
    w.steps = t + 1;
    if (r.done()) {
      w.terminated = r.terminated;
      break;
    }
  }
  return w;
}

double degrees(double rad) { return rad * 180 / std::numbers::pi; }

}  // namespace

TEST_CASE("Humanoid-v4's model has Gymnasium v4's sizes, time step, solver, ranges and gears") {
  const Humanoid env;
  const mjModel& m = env.model();
  CHECK(m.nq == kNq);
  CHECK(m.nv == kNv);
  CHECK(m.nu == kNu);
  CHECK(m.nbody == kNbody);
  CHECK(m.njnt == 18);  // the free root and 17 hinges
  CHECK(m.opt.timestep == 0.003);
  CHECK(env.frame_skip() == 5);
  CHECK(env.dt() == doctest::Approx(0.015).epsilon(1e-12));
  CHECK(m.opt.integrator == mjINT_RK4);
  CHECK(m.opt.solver == mjSOL_PGS);
  CHECK(m.opt.iterations == 50);
  CHECK(env.observation_space().str() == "Box(376,) float32");
  CHECK(env.action_space().str() == "Box(17,) float32");
  CHECK(env.action_space().bounds_str() == "[-0.4, 0.4]");
  // The root starts 1.4 m up, upright.
  CHECK(m.qpos0[2] == 1.4);
  CHECK(m.qpos0[3] == 1.0);
  // Gymnasium's actuator order and gears.
  const char* names[kNu] = {"abdomen_y",       "abdomen_z",   "abdomen_x",      "right_hip_x",
                            "right_hip_z",     "right_hip_y", "right_knee",     "left_hip_x",
                            "left_hip_z",      "left_hip_y",  "left_knee",      "right_shoulder1",
                            "right_shoulder2", "right_elbow", "left_shoulder1", "left_shoulder2",
                            "left_elbow"};
  const double gears[kNu] = {100, 100, 100, 100, 100, 300, 200, 100, 100,
                             300, 200, 25,  25,  25,  25,  25,  25};
  for (int i = 0; i < kNu; ++i) {
    CAPTURE(names[i]);
    CHECK(std::string(mj_id2name(&m, mjOBJ_ACTUATOR, i)) == names[i]);
    CHECK(m.actuator_gear[6 * i] == gears[i]);
    CHECK(mj_name2id(&m, mjOBJ_JOINT, names[i]) == m.actuator_trnid[2 * i]);
  }
  // Joint ranges, in degrees, of the hinges in qpos order.
  struct Range {
    const char* joint;
    double low, high;
  };
  for (const Range& r :
       {Range{"abdomen_z", -45, 45}, Range{"abdomen_y", -75, 30}, Range{"abdomen_x", -35, 35},
        Range{"right_hip_x", -25, 5}, Range{"right_hip_z", -60, 35}, Range{"right_hip_y", -110, 20},
        Range{"right_knee", -160, -2}, Range{"left_hip_y", -110, 20}, Range{"left_knee", -160, -2},
        Range{"right_shoulder1", -85, 60}, Range{"left_shoulder1", -60, 85},
        Range{"right_elbow", -90, 50}}) {
    CAPTURE(r.joint);
    const int j = mj_name2id(&m, mjOBJ_JOINT, r.joint);
    REQUIRE(j >= 0);
    CHECK(m.jnt_limited[j]);
    CHECK(degrees(m.jnt_range[2 * j]) == doctest::Approx(r.low).epsilon(1e-12));
    CHECK(degrees(m.jnt_range[2 * j + 1]) == doctest::Approx(r.high).epsilon(1e-12));
  }
  // The hips and the abdomen are damped 5, the knees and arms 1; the root not at all.
  CHECK(m.dof_damping[0] == 0);
  CHECK(m.dof_damping[6] == 5);
  CHECK(m.dof_damping[m.jnt_dofadr[mj_name2id(&m, mjOBJ_JOINT, "right_hip_y")]] == 5);
  CHECK(m.dof_damping[m.jnt_dofadr[mj_name2id(&m, mjOBJ_JOINT, "right_knee")]] == 1);
  CHECK(m.dof_damping[m.jnt_dofadr[mj_name2id(&m, mjOBJ_JOINT, "left_elbow")]] == 1);
}

TEST_CASE("Humanoid-v4: every reward term, the termination and the observation match by hand") {
  Humanoid env;
  std::vector<float> obs(kObs);
  env.reset(0, obs);
  check_obs(env, obs);
  // From a fixed state and action sequence the humanoid falls: the episode terminates, with
  // contact forces that v4 leaves out of the reward.
  env.set_state(fixed_state(env, 0.0));
  const Walk w = walk_by_hand(env, 1.0, 1000);
  CHECK(w.terminated);
  CHECK(w.steps > 5);
  CHECK(w.max_contact > 1.0);
  // Actions beyond the bounds are taken as given and charged unclipped.
  env.reset(1, obs);
  env.set_state(fixed_state(env, 0.0));
  const Walk strong = walk_by_hand(env, 2.0, 3);
  CHECK(strong.steps == 3);
  // Raised beyond 2.0 m: unhealthy after the first step (the fall above ends below 1.0 m).
  env.reset(2, obs);
  env.set_state(fixed_state(env, 0.65));
  const Walk high = walk_by_hand(env, 1.0, 10);
  CHECK(high.steps == 1);
  CHECK(high.terminated);
}

TEST_CASE("Humanoid-v4 under action_repeat=2 sums both reward terms named so, forward_reward too") {
  Humanoid plain, repeated;
  repeated.set_options({.action_repeat = 2});
  std::vector<float> obs_p(kObs), obs_r(kObs);
  plain.reset(3, obs_p);
  repeated.reset(3, obs_r);
  for (int t = 0; t < 3; ++t) {
    CAPTURE(t);
    const std::vector<float> a = action_at(t);
    double linvel = 0, forward = 0;
    for (int k = 0; k < 2; ++k) {
      plain.step(std::span<const float>(a), obs_p);
      linvel = k == 0 ? info(plain, "reward_linvel") : linvel + info(plain, "reward_linvel");
      forward = k == 0 ? info(plain, "forward_reward") : forward + info(plain, "forward_reward");
    }
    repeated.step(std::span<const float>(a), obs_r);
    REQUIRE(obs_r == obs_p);
    CHECK(info(repeated, "reward_linvel") == linvel);
    CHECK(info(repeated, "forward_reward") == forward);
    CHECK(info(repeated, "x_velocity") == info(plain, "x_velocity"));  // the last repeat's
  }
}

TEST_CASE("Humanoid-v4's reset draws U(-1e-2, 1e-2) around qpos0 and zero velocity") {
  Humanoid env;
  std::vector<float> obs(kObs);
  const mjModel& m = env.model();
  double biggest_q = 0, biggest_v = 0;
  for (uint64_t seed = 0; seed < 20; ++seed) {
    env.reset(seed, obs);
    const mjData& d = env.data();
    // The root's position and the hinges; the quaternion after MuJoCo normalised it in place.
    for (int i = 0; i < kNq; ++i)
      if (i < 3 || i >= 7) {
        CHECK(std::abs(d.qpos[i] - m.qpos0[i]) <= 1e-2);
        biggest_q = std::max(biggest_q, std::abs(d.qpos[i] - m.qpos0[i]));
      }
    double norm = 0;
    for (int i = 3; i < 7; ++i) norm += d.qpos[i] * d.qpos[i];
    CHECK(norm == doctest::Approx(1.0).epsilon(1e-12));
    for (int i = 4; i < 7; ++i) CHECK(std::abs(d.qpos[i]) <= 1.1e-2);
    for (int i = 0; i < kNv; ++i) {
      CHECK(std::abs(d.qvel[i]) <= 1e-2);
      biggest_v = std::max(biggest_v, std::abs(d.qvel[i]));
    }
    CHECK(env.steps() == 0);
    check_obs(env, obs);
  }
  // The noise is there, spread over its range.
  CHECK(biggest_q > 9e-3);
  CHECK(biggest_v > 9e-3);
}

TEST_CASE("Humanoid-v4 is truncated on step 1000") {
  Humanoid env;
  std::vector<float> obs(kObs);
  env.reset(4, obs);
  // Held upright by putting the standing state back after each step: only the limit ends it.
  const std::vector<double> standing = env.state();
  const std::vector<float> zero(kNu, 0.0f);
  for (int t = 1; t < 1000; ++t) {
    const StepResult r = env.step(std::span<const float>(zero), obs);
    REQUIRE(!r.done());
    env.set_state(standing);
  }
  const StepResult last = env.step(std::span<const float>(zero), obs);
  CHECK(last.truncated);
  CHECK(!last.terminated);
  CHECK(env.steps() == 1000);
}

TEST_CASE("Humanoid-v4 passes the env checker's contract: seeding, determinism, state") {
  Humanoid env;
  for (const envs::CheckResult& r : envs::check_env(env)) {
    CHECK_MESSAGE(r.ok, r.name << ": " << r.detail);
    CHECK(!r.skipped);
  }
}

TEST_CASE("Humanoid-v4 restores a snapshot and continues bit for bit") {
  // Snapshots after 1 to 8 steps: in some of them the root quaternion is one that MuJoCo's
  // normalisation changes in the last bit.
  for (int warmup = 1; warmup <= 8; ++warmup) {
    CAPTURE(warmup);
    envs::EnvPtr env = envs::make("Humanoid-v4"), copy = envs::make("Humanoid-v4");
    const envs::Space& space = env->action_space();
    std::vector<float> obs(kObs), box(kNu), a(kObs), b(kObs);
    Rng actions(127, Rng::kStreamAgent);
    env->reset(123, obs);
    for (int t = 0; t < warmup; ++t) env->step(space.sample(actions, box), obs);
    copy->restore(env->snapshot());
    CHECK(copy->snapshot() == env->snapshot());
    int mismatches = 0;
    for (int t = 0; t < 60; ++t) {
      const envs::ActionView action = space.sample(actions, box);
      const StepResult ra = env->step(action, a), rb = copy->step(action, b);
      mismatches += a != b || ra.reward != rb.reward || ra.terminated != rb.terminated ||
                    ra.truncated != rb.truncated;
      if (ra.done()) env->reset(std::nullopt, a);
      if (rb.done()) copy->reset(std::nullopt, b);
    }
    CHECK(mismatches == 0);
  }
}

TEST_CASE("Humanoid-v4's state carries the bodies' lagged xipos; a bad state is refused") {
  Humanoid env;
  std::vector<float> obs(kObs);
  env.reset(5, obs);
  const std::vector<float> a(kNu, 0.2f);
  env.step(std::span<const float>(a), obs);
  const std::vector<double> s = env.state();
  REQUIRE(s.size() == size_t(kNq + 2 * kNv + 3 * kNbody));
  // The last 3 nb values are xipos as the step left them, whose mass centre the step ended on
  // (info x_position, y_position) and the next one starts from.
  const mjData& d = env.data();
  CHECK(std::equal(s.begin() + kNq + 2 * kNv, s.end(), d.xipos));
  const std::array<double, 2> center = mass_center_by_hand(env);
  CHECK(center[0] == info(env, "x_position"));
  CHECK(center[1] == info(env, "y_position"));
  // Wrong sizes and a value that is not finite are refused, naming the accepted sizes.
  CHECK_THROWS_WITH_AS(env.set_state(std::vector<double>(5, 0.0)),
                       "Humanoid-v4: state has 5 values, expected 47 (qpos, qvel) or 70 (qpos, "
                       "qvel, qacc_warmstart) or 112 (qpos, qvel, qacc_warmstart, the lagged "
                       "body positions)",
                       std::invalid_argument);
  std::vector<double> bad = s;
  bad.back() = std::nan("");
  CHECK_THROWS_AS(env.set_state(bad), std::invalid_argument);
  CHECK(env.state() == s);
  // A NaN injected into MuJoCo's state: the step is truncated and flagged, reward 0.
  env.data().qvel[3] = std::nan("");
  const StepResult r = env.step(std::span<const float>(a), obs);
  CHECK(r.unstable);
  CHECK(r.truncated);
  CHECK(r.reward == 0);
}

TEST_CASE("a Humanoid-v4 vector env gives the same bytes on 1 and 2 threads") {
  const auto factory = [] { return envs::make("Humanoid-v4"); };
  envs::VectorEnv one(3, factory, 1), two(3, factory, 2, std::chrono::nanoseconds(0));
  one.reset(9);
  two.reset(9);
  Rng rng(9, Rng::kStreamAgent);
  std::vector<float> actions(3 * kNu);
  int mismatches = 0, ended = 0;
  for (int t = 0; t < 100; ++t) {
    for (int i = 0; i < 3; ++i)
      one.action_space().sample(rng, std::span<float>(actions).subspan(i * kNu, kNu));
    one.step(std::span<const float>(actions));
    two.step(std::span<const float>(actions));
    mismatches += !std::equal(one.obs().begin(), one.obs().end(), two.obs().begin()) ||
                  !std::equal(one.rewards().begin(), one.rewards().end(), two.rewards().begin());
    for (int i = 0; i < 3; ++i) ended += one.done(i);
  }
  CHECK(mismatches == 0);
  CHECK(ended > 0);  // the random humanoid falls within 100 steps
}

TEST_CASE("today's build reproduces the committed Humanoid-v4 trace (tests/data/mujoco)") {
  // The actions the trace was made with (tests/data/mujoco/README.md), one comma list.
  const std::string dir = std::string(ORTHORL_TEST_DATA) + "/mujoco/";
  std::ifstream actions_in(dir + "humanoid_v4_actions.txt");
  REQUIRE_MESSAGE(actions_in.good(), "cannot open tests/data/mujoco/humanoid_v4_actions.txt");
  std::vector<float> actions;
  // Each parsed as the CLI parses it: a double, then float.
  for (std::string v; std::getline(actions_in, v, ',');) actions.push_back(float(std::stod(v)));
  REQUIRE(actions.size() % kNu == 0);
  // Its lines: obs, reward, terminated, truncated and state (other fields are not compared).
  std::ifstream trace_in(dir + "humanoid_v4_trace.jsonl");
  REQUIRE_MESSAGE(trace_in.good(), "cannot open tests/data/mujoco/humanoid_v4_trace.jsonl");
  std::vector<nlohmann::json> golden;
  for (std::string line; std::getline(trace_in, line);)
    if (!line.empty()) golden.push_back(nlohmann::json::parse(line));
  REQUIRE(golden.size() == actions.size() / kNu + 1);

  Humanoid env;
  const std::vector<envs::TraceStep> steps = envs::trace(env, {}, actions, /*seed=*/7);
  REQUIRE(steps.size() == golden.size());
  for (size_t t = 0; t < steps.size(); ++t) {
    CAPTURE(t);
    const nlohmann::json& g = golden[t];
    const envs::TraceStep& s = steps[t];
    CHECK(g.at("t").get<int>() == s.t);
    CHECK(g.at("reward").get<double>() == s.result.reward);
    CHECK(g.at("terminated").get<bool>() == s.result.terminated);
    CHECK(g.at("truncated").get<bool>() == s.result.truncated);
    const std::vector<double> obs = g.at("obs").get<std::vector<double>>();
    const std::vector<double> state = g.at("state").get<std::vector<double>>();
    REQUIRE(obs.size() == s.obs.size());
    REQUIRE(state.size() == s.state.size());
    int obs_mismatches = 0, state_mismatches = 0;
    for (size_t i = 0; i < obs.size(); ++i) obs_mismatches += obs[i] != double(s.obs[i]);
    for (size_t i = 0; i < state.size(); ++i) state_mismatches += state[i] != s.state[i];
    CHECK(obs_mismatches == 0);
    CHECK(state_mismatches == 0);
  }
}
