// rliable-style statistics. BM_StratifiedBootstrap/<runs>/<tasks>: one 95% percentile interval
// of the IQM from 50,000 stratified resamples (the report's default), scores uniform in
// [0, 100). The Classic Control report bootstraps (10, 1) per variant and (10, 2) overall.
#include <benchmark/benchmark.h>

#include "rl/experiments/statistics.hpp"
#include "tensor/rng.hpp"

namespace {
using namespace orthorl;

void BM_StratifiedBootstrap(benchmark::State& state) {
  // Set up: a (runs, tasks) score matrix.
  Rng rng(3, 0);
  rl::Scores s(state.range(0), state.range(1));
  for (Eigen::Index i = 0; i < s.size(); ++i) s.data()[i] = 100 * rng.uniform();
  // Timed: the interval with the default options.
  for (auto _ : state) {
    const rl::Interval ci = rl::stratified_bootstrap(s, rl::Aggregate::kIqm, {});
    benchmark::DoNotOptimize(ci);
  }
}
BENCHMARK(BM_StratifiedBootstrap)
    ->Args({10, 1})
    ->Args({10, 2})
    ->Args({100, 5})
    ->Unit(benchmark::kMillisecond);
}  // namespace

BENCHMARK_MAIN();
