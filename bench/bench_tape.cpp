// The tape's per-op overhead: a chain of kChain adds on (1, 4) tensors, so small that the
// arithmetic is a few cycles and the time is the tape's own bookkeeping (push a node, check
// shapes, dispatch the backward routine). Prints nanoseconds per op.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>

#include "autograd/ops.hpp"
#include "bench/median_reporter.hpp"

namespace {

using orthorl::Shape;
using orthorl::Tensor;
using orthorl::autograd::Tape;
using orthorl::autograd::Var;

constexpr int kChain = 32;  // adds per iteration

// y = x + b + b + ... (kChain adds), x requiring grad so that every node records a backward.
Var add_chain(Tape<float>& t, const Tensor& x, Tensor& dx, const Tensor& b) {
  Var y = t.leaf(x, &dx);
  const Var c = t.leaf(b);
  for (int i = 0; i < kChain; ++i) y = orthorl::autograd::add(t, y, c);
  return y;
}

// One iteration: clear, the chain forward.
void BM_TapeAddChain_forward(benchmark::State& state) {
  const Tensor x(Shape{1, 4}, 0.5f), b(Shape{1, 4}, 0.25f);
  Tensor dx(Shape{1, 4});
  Tape<float> tape;
  for (auto _ : state) {
    tape.clear();
    Var y = add_chain(tape, x, dx, b);
    benchmark::DoNotOptimize(tape.value(y).data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * kChain);
}

// One iteration: clear, the chain forward, backward with a seed.
void BM_TapeAddChain_forward_backward(benchmark::State& state) {
  const Tensor x(Shape{1, 4}, 0.5f), b(Shape{1, 4}, 0.25f), seed(Shape{1, 4}, 1.0f);
  Tensor dx(Shape{1, 4});
  Tape<float> tape;
  for (auto _ : state) {
    tape.clear();
    Var y = add_chain(tape, x, dx, b);
    tape.backward(y, seed);
    benchmark::DoNotOptimize(dx.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * kChain);
}

BENCHMARK(BM_TapeAddChain_forward);
BENCHMARK(BM_TapeAddChain_forward_backward);

}  // namespace

int main(int argc, char** argv) {
  orthorl::bench::MedianReporter reporter(argc, argv);
  if (!orthorl::bench::run_benchmarks(argc, argv, reporter)) return 1;

  // Nanoseconds per op from the medians (the two leaves are counted in, not subtracted).
  std::FILE* out = reporter.summary_stream();
  std::fprintf(out, "\nper-op overhead, chain of %d adds on (1,4) tensors (target < 100 ns):\n",
               kChain);
  for (const char* name : {"BM_TapeAddChain_forward", "BM_TapeAddChain_forward_backward"}) {
    const double sec = reporter.seconds(name);
    if (std::isnan(sec)) continue;  // filtered out
    const double ns = sec * 1e9 / kChain;
    std::fprintf(out, "  %-34s %7.1f ns/op  %s\n", name, ns,
                 ns < 100 ? "under 100 ns" : "OVER 100 ns");
  }
  return 0;
}
