// One PPO minibatch update as `orthorl train` runs it (rl::PpoAgent::update: forward through
// the encoder, projection and both heads, the clipped losses, backward, global-norm clipping,
// Adam), in microseconds for a bottleneck and the baseline, its GEMM FLOP count and its FLOP
// floor at this CPU's measured single-core fp32 peak (bench/fma_peak.hpp, same program):
//   - minatar: the minatar-ppo preset's conv network on Breakout-MinAtar, 1024 rows, at 1 thread
//     and at 2 with the large products cut into blocks across an OpenMP team (tensor/gemm.hpp;
//     the same bytes), with the speed-up of 2 threads over 1;
//   - mujoco: the halfcheetah-ppo preset's MLP and Gaussian head on HalfCheetah-v4, at the
//     preset's 40-row minibatches (64 envs x 20 steps / 32) and at the paper's 1280 (2048 x 20 /
//     32), 1 thread.
// M = minibatch rows, C = channels, F = conv filters, P = conv output pixels (8 x 8),
// D = encoder width, k = bottleneck, A = actions.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "bench/fma_peak.hpp"
#include "bench/median_reporter.hpp"
#include "envs/registry.hpp"
#include "rl/agents/ppo.hpp"
#include "tensor/gemm.hpp"

namespace {

using orthorl::nn::ProjectionMode;

enum class Task { kMinAtar, kMuJoCo };

struct Variant {
  Task task;
  int rows;  // M
  int k;
  ProjectionMode mode;
  int threads;
};

constexpr int kWidth = 256;  // D of both presets
const std::vector<Variant> kVariants = {
    {Task::kMinAtar, 1024, 3, ProjectionMode::kFixed, 1},
    {Task::kMinAtar, 1024, kWidth, ProjectionMode::kNone, 1},
    {Task::kMinAtar, 1024, 3, ProjectionMode::kFixed, 2},
    {Task::kMinAtar, 1024, kWidth, ProjectionMode::kNone, 2},
    {Task::kMuJoCo, 40, 14, ProjectionMode::kFixed, 1},
    {Task::kMuJoCo, 40, kWidth, ProjectionMode::kNone, 1},
    {Task::kMuJoCo, 1280, 14, ProjectionMode::kFixed, 1},
    {Task::kMuJoCo, 1280, kWidth, ProjectionMode::kNone, 1}};

// GEMM multiply-adds of a layer's forward (in x out), and of its backward: dW always, dX unless
// its input takes no gradient (the observations); a fixed B has dX only.
struct Macs {
  double forward = 0, backward = 0;
  void layer(double in, double out, bool input_grad, bool weight_grad = true) {
    forward += in * out;
    backward += (input_grad ? in * out : 0.0) + (weight_grad ? in * out : 0.0);
  }
};

// The update's GEMM FLOPs (a multiply-add counts as two).
double ppo_update_flops(const Variant& v) {
  Macs m;
  const bool bottleneck = v.mode != ProjectionMode::kNone;
  const double h = bottleneck ? v.k : kWidth;  // the heads' input
  if (v.task == Task::kMinAtar) {
    constexpr double kChannels = 4, kFilters = 16, kPixels = 64, kTaps = 9, kActions = 3;
    m.layer(kPixels * kChannels * kTaps, kFilters, false);  // the conv: P F C taps, dW only
    m.layer(kPixels * kFilters, kWidth, true);
    if (bottleneck) m.layer(kWidth, v.k, true, false);
    m.layer(h, kActions + 1, true);  // actor and critic heads, 0 hidden layers
  } else {
    constexpr double kObs = 17, kActions = 6, kHead = 128;
    m.layer(kObs, kWidth, false);
    m.layer(kWidth, kWidth, true);
    if (bottleneck) m.layer(kWidth, v.k, true, false);
    for (const double out : {kActions, 1.0}) {  // actor, critic: 2 hidden layers of 128
      m.layer(h, kHead, true);
      m.layer(kHead, kHead, true);
      m.layer(kHead, out, true);
    }
  }
  return 2.0 * v.rows * (m.forward + m.backward);
}

std::string variant_name(const Variant& v) {
  return std::string("BM_PpoUpdate_") + (v.task == Task::kMinAtar ? "minatar" : "mujoco") +
         "_" + orthorl::nn::to_string(v.mode) + "/rows:" + std::to_string(v.rows) +
         "/k:" + std::to_string(v.k) + "/threads:" + std::to_string(v.threads);
}
// The name its results carry: timed in wall-clock time (UseRealTime).
std::string result_name(const Variant& v) { return variant_name(v) + "/real_time"; }

// A minibatch of real observations (uniform-random play, 64 envs), its actions those played;
// the rest of the batch is drawn, since the update's cost does not depend on its values.
orthorl::rl::PpoBatch batch_of(const std::string& env, int rows) {
  orthorl::rl::PpoBatch b;
  orthorl::envs::VectorEnv envs(64, [&] { return orthorl::envs::make(env); }, 1);
  envs.reset(1);
  orthorl::Rng rng(2);
  const orthorl::envs::Space& space = envs.action_space();
  const bool discrete = space.kind == orthorl::envs::Space::Kind::kDiscrete;
  const int o = envs.obs_size(), a = discrete ? 1 : int(space.numel());
  b.obs.resize(orthorl::Shape{rows, o});
  if (!discrete) b.box_action.resize(orthorl::Shape{rows, a});
  for (auto* t : {&b.logprob, &b.advantage, &b.value, &b.ret}) t->resize(orthorl::Shape{rows, 1});
  std::vector<int> indices(64);
  std::vector<float> floats(size_t(64) * a);
  for (int row = 0; row < rows; row += 64) {
    const int n = std::min(64, rows - row);
    const auto obs = envs.obs();
    std::copy(obs.begin(), obs.begin() + int64_t(n) * o, b.obs.data() + int64_t(row) * o);
    if (discrete) {
      for (int& i : indices) i = int(rng.integer(space.n));
      envs.step(indices);
      b.action.insert(b.action.end(), indices.begin(), indices.begin() + n);
    } else {
      for (float& x : floats) x = float(rng.uniform(-1.0, 1.0));
      envs.step(floats);
      std::copy(floats.begin(), floats.begin() + int64_t(n) * a,
                b.box_action.data() + int64_t(row) * a);
    }
  }
  for (int i = 0; i < rows; ++i) {
    b.logprob[i] = float(-2.0 + 0.1 * rng.normal());
    b.advantage[i] = float(rng.normal());
    b.value[i] = float(rng.normal());
    b.ret[i] = float(rng.normal());
  }
  return b;
}

void bm_ppo_update(benchmark::State& state, Variant v) {
  const bool minatar = v.task == Task::kMinAtar;
  const std::string env = minatar ? "Breakout-MinAtar" : "HalfCheetah-v4";
  orthorl::rl::PpoExperiment c =
      minatar ? orthorl::rl::ppo_defaults(env) : orthorl::rl::ppo_mujoco_defaults(env);
  c.network.projection = v.mode;
  c.network.k = v.k;
  orthorl::rl::PpoAgent agent(c, 1);
  const orthorl::GemmThreadsScope threads(v.threads);
  const orthorl::rl::PpoBatch batch = batch_of(env, v.rows);
  for (int i = 0; i < 2; ++i) agent.update(batch);  // warm-up: the tape reaches its size
  for (auto _ : state) {
    double loss = agent.update(batch);
    benchmark::DoNotOptimize(loss);
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * v.rows);
  state.counters["GFLOP/s"] = benchmark::Counter(
      double(state.iterations()) * ppo_update_flops(v) * 1e-9,
      benchmark::Counter::kIsRate);
}

}  // namespace

int main(int argc, char** argv) {
  orthorl::bench::register_fma_peak();
  for (const Variant& v : kVariants)
    benchmark::RegisterBenchmark(variant_name(v).c_str(), bm_ppo_update, v)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
  orthorl::bench::MedianReporter reporter(argc, argv);
  if (!orthorl::bench::run_benchmarks(argc, argv, reporter)) return 1;

  // Summary from the medians of this run: time, FLOPs, floor at peak, ratio to the floor.
  std::FILE* out = reporter.summary_stream();
  const double peak = orthorl::bench::report_fma_peak(reporter);
  // CPU time is the calling thread's, so the 2-thread rows compare wall times.
  std::fprintf(out, "%-38s %8s %8s %8s %8s %9s %8s %17s\n", "variant", "cpu ms", "wall ms",
               "GFLOP", "GFLOP/s", "floor ms", "x floor", "wall vs 1 thread");
  for (const Variant& v : kVariants) {
    const double sec = reporter.seconds(result_name(v));
    if (std::isnan(sec)) continue;  // filtered out
    const double flops = ppo_update_flops(v), floor = flops / peak;
    const double wall = reporter.wall_seconds(result_name(v));
    const double one = reporter.wall_seconds(result_name({v.task, v.rows, v.k, v.mode, 1}));
    // At 1 thread the rate and the floor ratio are of the CPU time, at 2 of the wall time.
    const double t = v.threads == 1 ? sec : wall;
    std::fprintf(out, "%-38s %8.3f %8.3f %8.4f %8.1f %9.3f %7.2fx %16.2fx\n",
                 variant_name(v).substr(std::string("BM_PpoUpdate_").size()).c_str(), sec * 1e3,
                 wall * 1e3, flops * 1e-9, flops / t * 1e-9, floor * 1e3, t / floor, one / wall);
  }
  return 0;
}
