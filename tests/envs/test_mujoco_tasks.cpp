// HalfCheetah-v4, Hopper-v4, Walker2d-v4 (envs/mujoco/): the model's figures, and each reward
// term, the termination and the observation layout of a fixed state and action sequence,
// computed here by hand from Gymnasium's definitions on qpos and qvel read back after each step.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <span>
#include <string>
#include <vector>

#include "envs/checker.hpp"
#include "envs/mujoco/half_cheetah.hpp"
#include "envs/mujoco/hopper.hpp"
#include "envs/mujoco/walker2d.hpp"
#include "envs/registry.hpp"

namespace envs = orthorl::envs;
using envs::MujocoEnv;
using envs::StepResult;

namespace {

std::vector<double> qpos_of(const MujocoEnv& env) {
  return {env.data().qpos, env.data().qpos + env.model().nq};
}
std::vector<double> qvel_of(const MujocoEnv& env) {
  return {env.data().qvel, env.data().qvel + env.model().nv};
}

// The info entry named name of the last step.
double info(const MujocoEnv& env, const std::string& name) {
  for (const envs::InfoItem& item : env.info())
    if (item.name == name) return item.value;
  FAIL("no info entry " << name);
  return 0;
}

// A fixed action sequence: action t, element i = 0.9 sin(0.7 t + 1.3 i) (inside [-1, 1]).
std::vector<float> action_at(int t, int nu) {
  std::vector<float> a(nu);
  for (int i = 0; i < nu; ++i) a[i] = float(0.9 * std::sin(0.7 * t + 1.3 * i));
  return a;
}

// sum(a^2) as NumPy adds fewer than 8 float64 squares: left to right.
double sum_sq(const std::vector<float>& a) {
  double s = 0;
  for (const float x : a) s += double(x) * double(x);
  return s;
}

// The observation qpos[1:], then qvel clipped to [-clip, clip] (clip 0: none).
void check_obs(const std::vector<float>& obs, const std::vector<double>& qpos,
               const std::vector<double>& qvel, double clip) {
  REQUIRE(obs.size() == qpos.size() - 1 + qvel.size());
  size_t j = 0;
  for (size_t i = 1; i < qpos.size(); ++i) CHECK(obs[j++] == float(qpos[i]));
  for (const double v : qvel) CHECK(obs[j++] == float(clip > 0 ? std::clamp(v, -clip, clip) : v));
}

}  // namespace

TEST_CASE("the MuJoCo tasks' models have Gymnasium v4's sizes, bounds, time steps and spaces") {
  struct Expected {
    const char* id;
    int nq, nv, nu, obs;
    double timestep, dt;
  };
  for (const Expected& e : {Expected{"HalfCheetah-v4", 9, 9, 6, 17, 0.01, 0.05},
                            Expected{"Hopper-v4", 6, 6, 3, 11, 0.002, 0.008},
                            Expected{"Walker2d-v4", 9, 9, 6, 17, 0.002, 0.008}}) {
    CAPTURE(e.id);
    const envs::EnvPtr made = envs::make(e.id);
    const auto& env = dynamic_cast<const MujocoEnv&>(*made);
    CHECK(env.model().nq == e.nq);
    CHECK(env.model().nv == e.nv);
    CHECK(env.model().nu == e.nu);
    CHECK(env.model().opt.timestep == e.timestep);
    CHECK(env.dt() == doctest::Approx(e.dt).epsilon(1e-12));
    CHECK(env.observation_space().str() == "Box(" + std::to_string(e.obs) + ",) float32");
    CHECK(env.action_space().str() == "Box(" + std::to_string(e.nu) + ",) float32");
    CHECK(env.action_space().bounds_str() == "[-1, 1]");
  }
  // HalfCheetah weighs 14 kg (settotalmass); Euler for the cheetah, RK4 for the walkers.
  const envs::HalfCheetah cheetah;
  double mass = 0;
  for (int b = 0; b < cheetah.model().nbody; ++b) mass += cheetah.model().body_mass[b];
  CHECK(mass == doctest::Approx(14.0).epsilon(1e-12));
  CHECK(cheetah.model().opt.integrator == mjINT_EULER);
  CHECK(envs::Hopper().model().opt.integrator == mjINT_RK4);
  CHECK(envs::Walker2d().model().opt.integrator == mjINT_RK4);
}

TEST_CASE("HalfCheetah-v4: reward_run, reward_ctrl and the observation match Gymnasium's formulas") {
  envs::HalfCheetah env;
  std::vector<float> obs(17);
  env.reset(0, obs);
  // A fixed state: qpos0 plus an offset per joint, and a velocity per joint.
  std::vector<double> state = qpos_of(env);
  for (int i = 0; i < 9; ++i) state[i] += 0.05 * (i % 2 ? -1 : 1) * (i + 1) / 9;
  for (int i = 0; i < 9; ++i) state.push_back(0.1 * (i - 4));
  env.set_state(state);
  const double dt = env.model().opt.timestep * 5;  // timestep x frame_skip
  for (int t = 0; t < 40; ++t) {
    CAPTURE(t);
    const std::vector<float> a = action_at(t, 6);
    const double x_before = env.data().qpos[0];
    const StepResult r = env.step(std::span<const float>(a), obs);
    const std::vector<double> qpos = qpos_of(env), qvel = qvel_of(env);
    const double x_velocity = (qpos[0] - x_before) / dt;
    const double ctrl_cost = 0.1 * sum_sq(a);
    CHECK(info(env, "x_position") == qpos[0]);
    CHECK(info(env, "x_velocity") == x_velocity);
    CHECK(info(env, "reward_run") == 1.0 * x_velocity);
    CHECK(info(env, "reward_ctrl") == -ctrl_cost);
    CHECK(r.reward == 1.0 * x_velocity - ctrl_cost);
    CHECK(!r.terminated);
    CHECK(!r.truncated);
    CHECK(!r.unstable);
    check_obs(obs, qpos, qvel, 0);
  }
}

TEST_CASE("HalfCheetah-v4 never terminates and is truncated on step 1000") {
  envs::HalfCheetah env;
  std::vector<float> obs(17);
  env.reset(3, obs);
  const std::vector<float> a = {1, -1, 1, -1, 1, -1};
  for (int t = 1; t < 1000; ++t) {
    const StepResult r = env.step(std::span<const float>(a), obs);
    REQUIRE(!r.done());
  }
  const StepResult last = env.step(std::span<const float>(a), obs);
  CHECK(last.truncated);
  CHECK(!last.terminated);
}

// The planar walkers' step by hand: forward, survive and ctrl terms, health on the state after.
struct Walker {
  const char* id;
  double z_low, z_high, angle_low, angle_high;
  bool state_in_range;
};

bool healthy_by_hand(const Walker& w, const std::vector<double>& qpos,
                     const std::vector<double>& qvel) {
  bool in_range = true;
  if (w.state_in_range) {
    for (size_t i = 2; i < qpos.size(); ++i) in_range = in_range && -100 < qpos[i] && qpos[i] < 100;
    for (const double v : qvel) in_range = in_range && -100 < v && v < 100;
  }
  return in_range && w.z_low < qpos[1] && qpos[1] < w.z_high && w.angle_low < qpos[2] &&
         qpos[2] < w.angle_high;
}

// Steps from a fixed state until the episode ends (or 1000 steps), checking every term.
// Returns the number of steps taken and whether the episode terminated.
std::pair<int, bool> walk_by_hand(MujocoEnv& env, const Walker& w, double angle0) {
  std::vector<float> obs(env.observation_space().numel());
  env.reset(0, obs);
  const int nq = env.model().nq, nv = env.model().nv, nu = env.model().nu;
  std::vector<double> state = qpos_of(env);
  state[2] = angle0;
  for (int i = 3; i < nq; ++i) state[i] = -0.02 * (i - 2);
  for (int i = 0; i < nv; ++i) state.push_back(0.05 * (i % 3 - 1));
  env.set_state(state);
  const double dt = env.model().opt.timestep * 4;
  for (int t = 0; t < 1000; ++t) {
    CAPTURE(t);
    const std::vector<float> a = action_at(t, nu);
    const double x_before = env.data().qpos[0];
    const StepResult r = env.step(std::span<const float>(a), obs);
    const std::vector<double> qpos = qpos_of(env), qvel = qvel_of(env);
    const double x_velocity = (qpos[0] - x_before) / dt;
    const double ctrl_cost = 1e-3 * sum_sq(a);
    CHECK(info(env, "x_position") == qpos[0]);
    CHECK(info(env, "x_velocity") == x_velocity);
    CHECK(info(env, "reward_forward") == 1.0 * x_velocity);
    CHECK(info(env, "reward_ctrl") == -ctrl_cost);
    CHECK(info(env, "reward_survive") == 1.0);  // v4: paid on the terminating step too
    CHECK(r.reward == (1.0 * x_velocity + 1.0) - ctrl_cost);
    CHECK(r.terminated == !healthy_by_hand(w, qpos, qvel));
    CHECK(!r.unstable);
    check_obs(obs, qpos, qvel, 10);
    if (r.done()) return {t + 1, r.terminated};
  }
  return {1000, false};
}

TEST_CASE("Hopper-v4: each reward term, the health test and the observation match by hand") {
  const Walker w{"Hopper-v4", 0.7, INFINITY, -0.2, 0.2, true};
  envs::Hopper env;
  // Upright, a fixed action sequence: the hopper falls over and the episode terminates.
  const auto [steps, terminated] = walk_by_hand(env, w, 0.01);
  CHECK(terminated);
  CHECK(steps > 1);
  // Pitched beyond 0.2 rad: unhealthy after the first step.
  const auto [steps_pitched, terminated_pitched] = walk_by_hand(env, w, 0.25);
  CHECK(steps_pitched == 1);
  CHECK(terminated_pitched);
}

TEST_CASE("Walker2d-v4: each reward term, the health test and the observation match by hand") {
  const Walker w{"Walker2d-v4", 0.8, 2.0, -1.0, 1.0, false};
  envs::Walker2d env;
  const auto [steps, terminated] = walk_by_hand(env, w, 0.01);
  CHECK(steps > 1);
  CHECK(terminated);
  const auto [steps_pitched, terminated_pitched] = walk_by_hand(env, w, 1.2);
  CHECK(steps_pitched == 1);
  CHECK(terminated_pitched);
}

TEST_CASE("the MuJoCo tasks' resets draw Gymnasium's noise around qpos0") {
  std::vector<float> obs(17);
  envs::HalfCheetah cheetah;
  cheetah.reset(11, obs);
  const mjModel& m = cheetah.model();
  for (int i = 0; i < m.nq; ++i) CHECK(std::abs(cheetah.data().qpos[i] - m.qpos0[i]) <= 0.1);
  double biggest = 0;  // 0.1 N(0, 1): some draw beyond 0.005 of nine
  for (int i = 0; i < m.nv; ++i) biggest = std::max(biggest, std::abs(cheetah.data().qvel[i]));
  CHECK(biggest > 0.005);
  envs::Hopper hopper;
  std::vector<float> hobs(11);
  hopper.reset(11, hobs);
  for (int i = 0; i < hopper.model().nq; ++i)
    CHECK(std::abs(hopper.data().qpos[i] - hopper.model().qpos0[i]) <= 5e-3);
  for (int i = 0; i < hopper.model().nv; ++i) CHECK(std::abs(hopper.data().qvel[i]) <= 5e-3);
  CHECK(hopper.data().qpos[1] == doctest::Approx(1.25).epsilon(5e-3));
}
