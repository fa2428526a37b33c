// matmul GFLOP/s through autograd::matmul (forward only) at the shapes orthorl's networks use,
// beside this CPU's single-core fp32 peak from an FMA loop; prints the fraction of peak.
// Shapes: a (N, K) x b (K, M) -> y (N, M); FLOPs = 2 N K M.
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <string>

#include "autograd/ops.hpp"
#include "bench/fma_peak.hpp"
#include "bench/median_reporter.hpp"
#include "tensor/rng.hpp"

namespace {

using orthorl::Shape;
using orthorl::Tensor;
using orthorl::autograd::Tape;
using orthorl::autograd::Var;

struct MatmulShape {
  int n, k, m;
  const char* use;  // where the shape occurs
};

constexpr std::array<MatmulShape, 4> kShapes{{
    {128, 4, 128, "tiny inner dimension"},
    {128, 128, 128, "MLP hidden layer, batch 128"},
    {256, 1600, 256, "flattened 16x10x10 conv features to hidden, batch 256"},
    {4096, 256, 256, "large batch hidden layer"},
}};

std::string shape_name(const MatmulShape& s) {
  return "BM_Matmul_forward/" + std::to_string(s.n) + "x" + std::to_string(s.k) + "*" +
         std::to_string(s.k) + "x" + std::to_string(s.m);
}

double flops(const MatmulShape& s) { return 2.0 * s.n * s.k * s.m; }

Tensor uniform_tensor(const Shape& shape, orthorl::Rng& rng) {
  Tensor t(shape);
  for (int64_t i = 0; i < t.numel(); ++i) t[i] = float(rng.uniform(-1, 1));
  return t;
}

// One iteration: clear the tape, two leaves, one matmul forward.
void bm_matmul(benchmark::State& state, MatmulShape s) {
  orthorl::Rng rng(1);
  const Tensor a = uniform_tensor(Shape{s.n, s.k}, rng);
  const Tensor b = uniform_tensor(Shape{s.k, s.m}, rng);
  Tape<float> tape;
  for (auto _ : state) {
    tape.clear();
    Var y = orthorl::autograd::matmul(tape, tape.leaf(a), tape.leaf(b));
    benchmark::DoNotOptimize(tape.value(y).data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(flops(s)));
  state.counters["GFLOP/s"] =
      benchmark::Counter(double(state.iterations()) * flops(s) * 1e-9, benchmark::Counter::kIsRate);
}

}  // namespace

int main(int argc, char** argv) {
  // The peak first, then every shape.
  orthorl::bench::register_fma_peak();
  for (const MatmulShape& s : kShapes)
    benchmark::RegisterBenchmark(shape_name(s).c_str(), bm_matmul, s)
        ->Unit(benchmark::kMicrosecond);
  orthorl::bench::MedianReporter reporter(argc, argv);
  if (!orthorl::bench::run_benchmarks(argc, argv, reporter)) return 1;

  // Summary from the medians of this run.
  std::FILE* out = reporter.summary_stream();
  const double peak = orthorl::bench::report_fma_peak(reporter);
  std::fprintf(out, "%-26s %10s %10s %8s  %s\n", "shape", "us", "GFLOP/s", "of peak", "use");
  for (const MatmulShape& s : kShapes) {
    const double sec = reporter.seconds(shape_name(s));
    if (std::isnan(sec)) continue;  // filtered out
    const double rate = flops(s) / sec;
    std::fprintf(out, "%-26s %10.2f %10.1f %7.1f%%  %s\n",
                 shape_name(s).substr(std::string("BM_Matmul_forward/").size()).c_str(), sec * 1e6,
                 rate * 1e-9, 100.0 * rate / peak, s.use);
  }
  return 0;
}
