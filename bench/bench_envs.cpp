// Environment throughput. BM_Env_step/<id>: steps per second of each registered env on one
// thread, the observation written every step, random actions (indices, or a Box's floats)
// drawn before the timed loop, ended episodes reset without a seed.
// BM_VectorEnv_step/<id>/threads:T: env steps per second of a VectorEnv of 64 copies on T threads
// (wall-clock time) at the default threshold, and .../threads:2/parallel with every step in
// parallel (VectorEnv's parallel_above = 0): what the threshold saves or would give up.
// BM_MjStep_raw/<id>: for each MuJoCo task, the physics alone on the same model: ctrl from the
// same random actions, mj_step frame_skip times and mj_rnePostConstraint once, with no reset
// (BM_Env_step/<id> over it is the wrapper's cost, resets included).
// BM_MjStep_episodes/<id>: the same physics along the env's own episodes: where the env's
// episodes end (Hopper, Walker2d and Humanoid fall within tens of random steps) the raw loop
// restarts from the states the env's resets left, so that BM_Env_step/<id> over it compares the
// same mix of airborne and fallen steps, instead of a body that lies on the floor for good.
// BM_ForkJoin_openmp: one two-thread `omp parallel for` over 64 items that each store one int,
// the fixed cost of a parallel vector step. BM_RoundTrip: one cache-line round trip between two
// threads, the floor under any fork and join.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <span>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "envs/mujoco/mujoco_env.hpp"
#include "envs/registry.hpp"
#include "envs/vector_env.hpp"
#include "tensor/rng.hpp"

namespace {
using orthorl::Rng;
namespace envs = orthorl::envs;

constexpr int kActionRows = 1 << 12;  // pre-drawn actions, cycled through
constexpr int kVectorCopies = 64;     // N of the vector env benchmark

// count uniform random indices of a Discrete space.
std::vector<int> draw_indices(const envs::Space& space, size_t count) {
  Rng rng(0, Rng::kStreamAgent);
  std::vector<int> a(count);
  for (int& x : a) x = int(rng.integer(uint64_t(space.n)));
  return a;
}

// count uniform random actions of a Box space, numel floats each (Space::sample).
std::vector<float> draw_floats(const envs::Space& space, size_t count) {
  Rng rng(0, Rng::kStreamAgent);
  const size_t a = size_t(space.numel());
  std::vector<float> x(count * a);
  for (size_t i = 0; i < count; ++i) space.sample(rng, std::span<float>(x).subspan(i * a, a));
  return x;
}

// Timed: one step per iteration with action_of(row), resetting ended episodes.
template <typename ActionOf>
void time_steps(benchmark::State& state, envs::Env& env, std::vector<float>& obs,
                const ActionOf& action_of) {
  size_t i = 0;
  for (auto _ : state) {
    const envs::StepResult r = env.step(action_of(i++ & (kActionRows - 1)), obs);
    if (r.done()) env.reset(std::nullopt, obs);
    benchmark::DoNotOptimize(obs.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(int64_t(state.iterations()));
}

void BM_Env_step(benchmark::State& state, const std::string& id) {
  // Set up: the env, its observation buffer and the actions.
  const envs::EnvPtr env = envs::make(id);
  const envs::Space& space = env->action_space();
  std::vector<float> obs(env->observation_space().numel());
  env->reset(0, obs);
  if (space.kind == envs::Space::Kind::kDiscrete) {
    const std::vector<int> actions = draw_indices(space, kActionRows);
    time_steps(state, *env, obs, [&actions](size_t r) { return actions[r]; });
  } else {
    const size_t a = size_t(space.numel());
    const std::vector<float> actions = draw_floats(space, kActionRows);
    time_steps(state, *env, obs, [&actions, a](size_t r) {
      return std::span<const float>(actions).subspan(r * a, a);
    });
  }
}

void BM_MjStep_raw(benchmark::State& state, const std::string& id) {
  // Set up: the task's model, data of its own from the task's reset state, the actions.
  const envs::EnvPtr made = envs::make(id);
  auto& env = dynamic_cast<envs::MujocoEnv&>(*made);
  std::vector<float> obs(env.observation_space().numel());
  env.reset(0, obs);
  const mjModel* m = &env.model();
  const envs::DataPtr d = envs::make_data(*m);
  std::copy(env.data().qpos, env.data().qpos + m->nq, d->qpos);
  std::copy(env.data().qvel, env.data().qvel + m->nv, d->qvel);
  mj_forward(m, d.get());
  const std::vector<float> actions = draw_floats(env.action_space(), kActionRows);
  const int nu = m->nu, frame_skip = env.frame_skip();
  size_t i = 0;
  for (auto _ : state) {
    const float* a = actions.data() + (i++ & (kActionRows - 1)) * size_t(nu);
    for (int j = 0; j < nu; ++j) d->ctrl[j] = a[j];
    for (int k = 0; k < frame_skip; ++k) mj_step(m, d.get());
    mj_rnePostConstraint(m, d.get());
    benchmark::DoNotOptimize(d->qpos);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(int64_t(state.iterations()));
}

void BM_MjStep_episodes(benchmark::State& state, const std::string& id) {
  // Set up: the env steps the actions from reset(0) as BM_Env_step does, recording before which
  // step it reset and the qpos and qvel each reset left.
  const envs::EnvPtr made = envs::make(id);
  auto& env = dynamic_cast<envs::MujocoEnv&>(*made);
  std::vector<float> obs(env.observation_space().numel());
  const std::vector<float> actions = draw_floats(env.action_space(), kActionRows);
  const mjModel* m = &env.model();
  const int nu = m->nu, nq = m->nq, nv = m->nv, frame_skip = env.frame_skip();
  std::vector<std::vector<double>> starts(kActionRows);  // empty: no reset before step r
  const auto record_start = [&](size_t r) {
    starts[r].assign(env.data().qpos, env.data().qpos + nq);
    starts[r].insert(starts[r].end(), env.data().qvel, env.data().qvel + nv);
  };
  env.reset(0, obs);
  record_start(0);
  for (size_t r = 0; r + 1 < kActionRows; ++r)
    if (env.step(std::span<const float>(actions).subspan(r * nu, nu), obs).done()) {
      env.reset(std::nullopt, obs);
      record_start(r + 1);
    }
  // Timed: the same actions on raw data, restarting where the env reset as its reset does
  // (mj_resetData, qpos and qvel, mj_forward), each cycle of the actions from the first start.
  const envs::DataPtr d = envs::make_data(*m);
  size_t i = 0;
  for (auto _ : state) {
    const size_t r = i++ & (kActionRows - 1);
    if (!starts[r].empty()) {
      mj_resetData(m, d.get());
      std::copy(starts[r].begin(), starts[r].begin() + nq, d->qpos);
      std::copy(starts[r].begin() + nq, starts[r].end(), d->qvel);
      mj_forward(m, d.get());
    }
    for (int j = 0; j < nu; ++j) d->ctrl[j] = actions[r * nu + j];
    for (int k = 0; k < frame_skip; ++k) mj_step(m, d.get());
    mj_rnePostConstraint(m, d.get());
    benchmark::DoNotOptimize(d->qpos);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(int64_t(state.iterations()));
}

// Timed: one vector step (64 env steps with autoreset) per iteration with row r of actions.
template <typename T>
void time_vector_steps(benchmark::State& state, envs::VectorEnv& v, const std::vector<T>& actions,
                       size_t width) {
  size_t row = 0;
  for (auto _ : state) {
    const size_t r = row++ & (kActionRows - 1);
    v.step(std::span<const T>(actions).subspan(r * width, width));
    benchmark::DoNotOptimize(v.obs().data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * kVectorCopies);
}

void BM_VectorEnv_step(benchmark::State& state, const std::string& id, int threads,
                       std::chrono::nanoseconds parallel_above) {
  // Set up: 64 copies and a block of actions per step.
  envs::VectorEnv v(
      kVectorCopies, [&id] { return envs::make(id); }, threads, parallel_above);
  const envs::Space& space = v.action_space();
  v.reset(0);
  const size_t rows = size_t(kActionRows) * kVectorCopies;
  if (space.kind == envs::Space::Kind::kDiscrete) {
    time_vector_steps(state, v, draw_indices(space, rows), kVectorCopies);
  } else {
    time_vector_steps(state, v, draw_floats(space, rows), size_t(kVectorCopies) * v.action_size());
  }
}
void BM_ForkJoin_openmp(benchmark::State& state) {
  std::vector<int> slots(kVectorCopies);
  for (auto _ : state) {
#pragma omp parallel for schedule(static) num_threads(2)
    for (int i = 0; i < kVectorCopies; ++i) slots[size_t(i)] = i;
    benchmark::DoNotOptimize(slots.data());
  }
}
BENCHMARK(BM_ForkJoin_openmp)->UseRealTime();

// One cache-line round trip between two threads: the caller stores a counter, the other thread
// sees it and stores it back on a line of its own. A fork and join hands over twice, so this is
// the least any parallel vector step costs on top of its halves, whatever the thread pool.
void BM_RoundTrip(benchmark::State& state) {
  struct alignas(64) Line {
    std::atomic<int64_t> v{0};
  };
  Line ping, pong;
  std::thread echo([&] {
    for (int64_t i = 1;; ++i) {
      int64_t p;
      while ((p = ping.v.load(std::memory_order_acquire)) >= 0 && p < i) {
      }
      if (p < 0) return;  // the end
      pong.v.store(i, std::memory_order_release);
    }
  });
  int64_t i = 0;
  for (auto _ : state) {
    ping.v.store(++i, std::memory_order_release);
    while (pong.v.load(std::memory_order_acquire) != i) {
    }
  }
  ping.v.store(-1, std::memory_order_release);
  echo.join();
}
BENCHMARK(BM_RoundTrip)->UseRealTime();
}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  // One benchmark per registered env, raw MuJoCo physics per MuJoCo task, then the vector env at 1 and 2 threads.
  for (const std::string& id : envs::registered_ids())
    benchmark::RegisterBenchmark(("BM_Env_step/" + id).c_str(), BM_Env_step, id);
  for (const std::string& id : envs::registered_ids())
    if (dynamic_cast<envs::MujocoEnv*>(envs::make(id).get()))
      benchmark::RegisterBenchmark(("BM_MjStep_raw/" + id).c_str(), BM_MjStep_raw, id);
  for (const std::string& id : envs::registered_ids())
    if (dynamic_cast<envs::MujocoEnv*>(envs::make(id).get()))
      benchmark::RegisterBenchmark(("BM_MjStep_episodes/" + id).c_str(), BM_MjStep_episodes, id);
  for (const std::string& id : envs::registered_ids())
    for (const auto& [name, threads, above] :
         {std::tuple{"threads:1", 1, envs::VectorEnv::kParallelAbove},
          std::tuple{"threads:2", 2, envs::VectorEnv::kParallelAbove},
          std::tuple{"threads:2/parallel", 2, std::chrono::nanoseconds(0)}})
      benchmark::RegisterBenchmark(("BM_VectorEnv_step/" + id + "/" + name).c_str(),
                                   BM_VectorEnv_step, id, threads, above)
          ->UseRealTime();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
