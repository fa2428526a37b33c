// The bottleneck's cost: OrthoProjection (fixed B) forward+backward beside a Linear D->D
// forward+backward on the same batch, and their ratio from the medians of one run.
// N = batch (256), D = encoder width, k = bottleneck.
//   projection: H = Z B (N,D)x(D,k); backward dZ = dH B^T only (B fixed) -> 4 N D k FLOPs
//   Linear:     Y = X W + b (N,D)x(D,D); backward dX = dY W^T, dW = X^T dY, db -> 6 N D^2 FLOPs
// One iteration: tape.clear(), forward, backward seeded with a fixed R (the gradient of
// sum(y * R)). Benchmarks run interleaved (Linear at D, then the projection at every k) so
// that each ratio compares neighbours in time.
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <string>

#include "autograd/ops.hpp"
#include "bench/median_reporter.hpp"
#include "nn/linear.hpp"
#include "nn/ortho_projection.hpp"

namespace {

using orthorl::Rng;
using orthorl::Shape;
using orthorl::Tensor;
using orthorl::autograd::Tape;
using orthorl::autograd::Var;

constexpr int kBatch = 256;
constexpr std::array<int, 5> kWidths{64, 128, 256, 512, 1024};
constexpr std::array<int, 7> kBottlenecks{1, 2, 4, 8, 16, 32, 64};
constexpr int kClaimD = 256, kClaimK = 4;
constexpr double kClaimRatio = 0.05;

std::string linear_name(int d) { return "BM_Linear_trainable/D:" + std::to_string(d); }
std::string projection_name(int d, int k) {
  return "BM_OrthoProjection_fixed/D:" + std::to_string(d) + "/k:" + std::to_string(k);
}

Tensor uniform_tensor(const Shape& shape, Rng& rng) {
  Tensor t(shape);
  for (int64_t i = 0; i < t.numel(); ++i) t[i] = float(rng.uniform(-1, 1));
  return t;
}

// Linear D->D with trainable W and b; x requires grad as a hidden layer's input does.
void bm_linear(benchmark::State& state, int d) {
  Rng rng(1);
  orthorl::nn::Linear layer(d, d, orthorl::nn::Init::kTorchDefault, rng);
  const Tensor x = uniform_tensor(Shape{kBatch, d}, rng);
  const Tensor seed = uniform_tensor(Shape{kBatch, d}, rng);
  Tensor dx(x.shape());
  Tape<float> tape;
  for (auto _ : state) {
    tape.clear();
    Var y = layer.forward(tape, tape.leaf(x, &dx));
    tape.backward(y, seed);
    benchmark::DoNotOptimize(dx.data());
    benchmark::DoNotOptimize(layer.weight.grad.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * kBatch);
}

// OrthoProjection (D, k) with a fixed B: the gradient flows to z only, as in training.
void bm_projection(benchmark::State& state, int d, int k) {
  Rng rng(2);
  orthorl::nn::OrthoProjection proj(d, k, orthorl::nn::ProjectionMode::kFixed,
                                    orthorl::nn::ProjectionInit::kQr, rng);
  const Tensor z = uniform_tensor(Shape{kBatch, d}, rng);
  const Tensor seed = uniform_tensor(Shape{kBatch, k}, rng);
  Tensor dz(z.shape());
  Tape<float> tape;
  for (auto _ : state) {
    tape.clear();
    Var h = proj.forward(tape, tape.leaf(z, &dz));
    tape.backward(h, seed);
    benchmark::DoNotOptimize(dz.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * kBatch);
}

}  // namespace

int main(int argc, char** argv) {
  // Interleaved registration: Linear(D), then the projection at each k for that D.
  for (int d : kWidths) {
    benchmark::RegisterBenchmark(linear_name(d).c_str(), bm_linear, d)
        ->Unit(benchmark::kMicrosecond);
    for (int k : kBottlenecks)
      benchmark::RegisterBenchmark(projection_name(d, k).c_str(), bm_projection, d, k)
          ->Unit(benchmark::kMicrosecond);
  }
  orthorl::bench::MedianReporter reporter(argc, argv);
  if (!orthorl::bench::run_benchmarks(argc, argv, reporter)) return 1;

  // Ratio table from the medians: measured time ratio beside the FLOP ratio 2k / (3D).
  std::FILE* out = reporter.summary_stream();
  std::fprintf(out, "\n%5s %3s %12s %12s %9s %10s\n", "D", "k", "proj us", "Linear us", "ratio",
               "FLOP ratio");
  for (int d : kWidths)
    for (int k : kBottlenecks) {
      const double p = reporter.seconds(projection_name(d, k)),
                   l = reporter.seconds(linear_name(d));
      if (std::isnan(p) || std::isnan(l)) continue;  // filtered out
      std::fprintf(out, "%5d %3d %12.2f %12.2f %8.2f%% %9.2f%%\n", d, k, p * 1e6, l * 1e6,
                   100 * p / l, 100 * 2.0 * k / (3.0 * d));
    }
  const double p = reporter.seconds(projection_name(kClaimD, kClaimK));
  const double l = reporter.seconds(linear_name(kClaimD));
  if (!std::isnan(p) && !std::isnan(l))
    std::fprintf(out, "D=%d, k=%d: projection / Linear = %.2f%%, %s the %.0f%% target\n", kClaimD,
                 kClaimK, 100 * p / l, p / l < kClaimRatio ? "under" : "NOT under",
                 100 * kClaimRatio);
  return 0;
}
