// One PPO minibatch update as `orthorl train` runs it (rl::PpoAgent::update: forward through
// the conv encoder, projection and both heads, the clipped losses, backward, global-norm
// clipping, Adam; the minatar-ppo preset's network on Breakout-MinAtar, 1024 rows), in
// microseconds for a bottleneck and the baseline, its GEMM FLOP count (ppo_update_flops) and its
// FLOP floor at this CPU's measured single-core fp32 peak (bench/fma_peak.hpp, same program);
// at 1 thread, and at 2 with the large products cut into blocks across an OpenMP team
// (tensor/gemm.hpp; the same bytes), with the speed-up of 2 threads over 1.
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

constexpr int kRows = 1024;  // M: 64 envs x 128 steps / 8 minibatches
constexpr int kChannels = 4, kFilters = 16, kPixels = 64, kTaps = 9, kWidth = 256, kActions = 3;

// GEMM FLOPs of one update (a multiply-add counts as two), per row:
//   forward  = 2 (P F C taps + P F D + [D k] + k (A + 1))
//   backward = 2 (P F C taps + 2 P F D + [D k] + 2 k (A + 1))   (the conv's dW only: the
//              observations need no gradient; dW and dX of the dense layer; dZ only, B is fixed)
double ppo_update_flops(int k, ProjectionMode mode) {
  const double conv = double(kPixels) * kFilters * kChannels * kTaps;
  const double dense = double(kPixels) * kFilters * kWidth;
  const double dk = mode == ProjectionMode::kNone ? 0.0 : double(kWidth) * k;
  const double heads = double(k) * (kActions + 1);
  return 2.0 * kRows * ((conv + dense + dk + heads) + (conv + 2 * dense + dk + 2 * heads));
}

struct Variant {
  int k;
  ProjectionMode mode;
  int threads;
};
const std::vector<Variant> kVariants = {{3, ProjectionMode::kFixed, 1},
                                        {kWidth, ProjectionMode::kNone, 1},
                                        {3, ProjectionMode::kFixed, 2},
                                        {kWidth, ProjectionMode::kNone, 2}};

std::string variant_name(const Variant& v) {
  return "BM_PpoUpdate_" + orthorl::nn::to_string(v.mode) + "/k:" + std::to_string(v.k) +
         "/threads:" + std::to_string(v.threads);
}
// The name its results carry: timed in wall-clock time (UseRealTime).
std::string result_name(const Variant& v) { return variant_name(v) + "/real_time"; }

// A minibatch of real Breakout observations (uniform-random play); the rest of the batch is
// drawn, since the update's cost does not depend on its values.
orthorl::rl::PpoBatch breakout_batch() {
  orthorl::rl::PpoBatch b;
  orthorl::envs::VectorEnv envs(64, [] { return orthorl::envs::make("Breakout-MinAtar"); }, 1);
  envs.reset(1);
  orthorl::Rng rng(2);
  const int o = envs.obs_size();
  b.obs.resize(orthorl::Shape{kRows, o});
  for (auto* t : {&b.logprob, &b.advantage, &b.value, &b.ret}) t->resize(orthorl::Shape{kRows, 1});
  std::vector<int> actions(64);
  for (int row = 0; row < kRows; row += 64) {
    const auto obs = envs.obs();
    std::copy(obs.begin(), obs.end(), b.obs.data() + int64_t(row) * o);
    for (int& a : actions) a = int(rng.integer(kActions));
    envs.step(actions);
    for (int i = 0; i < 64; ++i) b.action.push_back(actions[size_t(i)]);
  }
  for (int i = 0; i < kRows; ++i) {
    b.logprob[i] = float(std::log(1.0 / kActions) + 0.1 * rng.normal());
    b.advantage[i] = float(rng.normal());
    b.value[i] = float(rng.normal());
    b.ret[i] = float(rng.normal());
  }
  return b;
}

void bm_ppo_update(benchmark::State& state, Variant v) {
  orthorl::rl::PpoExperiment c = orthorl::rl::ppo_defaults("Breakout-MinAtar");
  c.network.projection = v.mode;
  c.network.k = v.k;
  orthorl::rl::PpoAgent agent(c, 1);
  const orthorl::GemmThreadsScope threads(v.threads);
  const orthorl::rl::PpoBatch batch = breakout_batch();
  for (int i = 0; i < 2; ++i) agent.update(batch);  // warm-up: the tape reaches its size
  for (auto _ : state) {
    double loss = agent.update(batch);
    benchmark::DoNotOptimize(loss);
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * kRows);
  state.counters["GFLOP/s"] = benchmark::Counter(
      double(state.iterations()) * ppo_update_flops(v.k, v.mode) * 1e-9,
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
  std::fprintf(out, "%-20s %8s %8s %8s %8s %9s %8s %17s\n", "variant", "cpu ms", "wall ms",
               "GFLOP", "GFLOP/s", "floor ms", "x floor", "wall vs 1 thread");
  for (const Variant& v : kVariants) {
    const double sec = reporter.seconds(result_name(v));
    if (std::isnan(sec)) continue;  // filtered out
    const double flops = ppo_update_flops(v.k, v.mode), floor = flops / peak;
    const double wall = reporter.wall_seconds(result_name(v));
    const double one = reporter.wall_seconds(result_name({v.k, v.mode, 1}));
    // At 1 thread the rate and the floor ratio are of the CPU time, at 2 of the wall time.
    const double t = v.threads == 1 ? sec : wall;
    std::fprintf(out, "%-20s %8.2f %8.2f %8.3f %8.1f %9.2f %7.2fx %16.2fx\n",
                 variant_name(v).substr(std::string("BM_PpoUpdate_").size()).c_str(), sec * 1e3,
                 wall * 1e3, flops * 1e-9, flops / t * 1e-9, floor * 1e3, t / floor, one / wall);
  }
  return 0;
}
