// The cost of permute in front of conv2d at the PPO encoder's shapes: conv2d forward+backward on
// (N, C, H, W) observations beside permute + conv2d forward+backward on the same observations
// stored (N, H, W, C) as MinAtar gives them, and permute alone; permute's share of the conv
// from the medians of one run, both as the difference of the first two and as the third.
// N = batch (1024, 64), H = W = 10, C = 4 (Breakout) or 10 (Seaquest), O = 16 filters 3x3,
// stride 1, no padding -> y (N, 16, 8, 8).
// One iteration: tape.clear(), forward, backward seeded with a fixed R (the gradient of
// sum(y * R)) into the conv's weight and bias. Observations take no gradient in an agent
// (input_grad:0); input_grad:1 also runs conv2d's col2im and permute's backward. permute alone
// runs forward only at input_grad:0 (nothing on its tape takes a gradient), forward+backward at 1.
// The conv's rate: its GEMM FLOPs (2 N P O K for y, as many for dW, and for dx at input_grad:1;
// P = 64 output pixels, K = 9 C) over the median time, and that against this CPU's measured
// single-core peak (bench/fma_peak.hpp, same program).
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <string>

#include "autograd/ops.hpp"
#include "bench/fma_peak.hpp"
#include "bench/median_reporter.hpp"
#include "nn/conv2d.hpp"

namespace {

using orthorl::Rng;
using orthorl::Shape;
using orthorl::Tensor;
using orthorl::autograd::Tape;
using orthorl::autograd::Var;

constexpr int kSide = 10, kFilters = 16, kKernel = 3;
constexpr std::array<int, 2> kBatches{1024, 64};
constexpr std::array<int, 2> kChannels{4, 10};  // Breakout, Seaquest
constexpr double kWorthNhwcConv = 0.10;         // permute's share above which an NHWC conv pays

// GEMM FLOPs of one forward+backward of the conv alone.
double conv_flops(int n, int c, bool input_grad) {
  const int out = kSide - kKernel + 1;
  const double product = 2.0 * n * out * out * kFilters * c * kKernel * kKernel;
  return product * (input_grad ? 3 : 2);
}

enum class Variant { kConv, kPermuteConv, kPermute };
constexpr std::array<const char*, 3> kVariantNames{"Conv2d_nchw", "Conv2d_permuted_nhwc",
                                                   "Permute_nhwc_to_nchw"};

std::string case_name(Variant v, int n, int c, bool input_grad) {
  return std::string("BM_") + kVariantNames[int(v)] + "/N:" + std::to_string(n) +
         "/C:" + std::to_string(c) + "/input_grad:" + std::to_string(int(input_grad));
}

Tensor uniform_tensor(const Shape& shape, Rng& rng) {
  Tensor t(shape);
  for (int64_t i = 0; i < t.numel(); ++i) t[i] = float(rng.uniform(-1, 1));
  return t;
}

// kConv: conv2d forward+backward on (N, C, H, W) observations. kPermuteConv: the observations
// are (N, H, W, C) and are permuted to (N, C, H, W) on the tape first. kPermute: that alone.
void bm_conv(benchmark::State& state, Variant v, int n, int c, bool input_grad) {
  Rng rng(1);
  orthorl::nn::Conv2d conv(c, kFilters, kKernel, 1, 0, orthorl::nn::Init::kOrthogonal, rng);
  const bool permuted = v != Variant::kConv;
  const Shape obs_shape = permuted ? Shape{n, kSide, kSide, c} : Shape{n, c, kSide, kSide};
  const Tensor obs = uniform_tensor(obs_shape, rng);
  const int out = kSide - kKernel + 1;
  const Tensor seed = uniform_tensor(Shape{n, kFilters, out, out}, rng);
  const Tensor permuted_seed = uniform_tensor(Shape{n, c, kSide, kSide}, rng);
  Tensor dobs(obs_shape);
  Tape<float> tape;
  for (auto _ : state) {
    tape.clear();
    Var x = tape.leaf(obs, input_grad ? &dobs : nullptr);
    if (permuted) x = orthorl::autograd::permute(tape, x, {0, 3, 1, 2});
    if (v != Variant::kPermute) {
      tape.backward(conv.forward(tape, x), seed);
    } else if (input_grad) {
      tape.backward(x, permuted_seed);
    }
    benchmark::DoNotOptimize(tape.value(x).data());
    benchmark::DoNotOptimize(conv.weight.grad.data());
    benchmark::DoNotOptimize(dobs.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * n);
}

}  // namespace

int main(int argc, char** argv) {
  // Registered in threes (conv, permute + conv, permute) at every shape.
  constexpr std::array<Variant, 3> kVariants{Variant::kConv, Variant::kPermuteConv,
                                             Variant::kPermute};
  orthorl::bench::register_fma_peak();
  for (int n : kBatches)
    for (int c : kChannels)
      for (bool input_grad : {false, true})
        for (Variant v : kVariants)
          benchmark::RegisterBenchmark(case_name(v, n, c, input_grad).c_str(), bm_conv, v, n, c,
                                       input_grad)
              ->Unit(benchmark::kMicrosecond);
  orthorl::bench::MedianReporter reporter(argc, argv);
  if (!orthorl::bench::run_benchmarks(argc, argv, reporter)) return 1;

  // Permute's share of the conv from the medians: (permute + conv) / conv - 1, and permute / conv;
  // the verdict reads the second, the direct one (the first subtracts two close, noisy times).
  std::FILE* out = reporter.summary_stream();
  const double peak = orthorl::bench::report_fma_peak(reporter);
  std::fprintf(out, "\n%5s %3s %10s %10s %8s %8s %16s %10s %11s %9s\n", "N", "C", "input_grad",
               "conv us", "GFLOP/s", "of peak", "permute+conv us", "difference", "permute us",
               "permute");
  double worst = -1;
  for (int n : kBatches)
    for (int c : kChannels)
      for (bool input_grad : {false, true}) {
        const double conv = reporter.seconds(case_name(Variant::kConv, n, c, input_grad));
        const double both = reporter.seconds(case_name(Variant::kPermuteConv, n, c, input_grad));
        const double alone = reporter.seconds(case_name(Variant::kPermute, n, c, input_grad));
        if (std::isnan(conv) || std::isnan(both) || std::isnan(alone)) continue;  // filtered out
        const double rate = conv_flops(n, c, input_grad) / conv;
        std::fprintf(out, "%5d %3d %10d %10.1f %8.1f %7.1f%% %16.1f %+9.1f%% %11.1f %8.1f%%\n", n,
                     c, int(input_grad), conv * 1e6, rate * 1e-9, 100 * rate / peak, both * 1e6,
                     100 * (both / conv - 1), alone * 1e6, 100 * alone / conv);
        worst = std::max(worst, alone / conv);
      }
  if (worst >= 0)
    std::fprintf(out, "largest permute share %.1f%%: %s\n", 100 * worst,
                 worst > kWorthNhwcConv ? "above 10%, an NHWC conv2d would pay"
                                        : "within 10%, permute suffices");
  return 0;
}
