// The DQN update that `orthorl train` runs (rl::DqnAgent::update: TD targets from the target
// network, MSE loss, backward, Adam; the cartpole-dqn preset's network) in microseconds for
// several bottlenecks, its GEMM FLOP count (dqn_step_flops) and its FLOP floor at this CPU's
// measured single-core fp32 peak (the FMA loop of bench/fma_peak.hpp, run in the same program).
// Beside each step: the same GEMMs alone through orthorl::gemm on plain matrices, so that the
// distance from the floor splits into GEMM efficiency and everything else (elementwise ops,
// tape, Adam).
// N = batch, O = observation width, H = hidden width, k = bottleneck, A = actions.
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <string>

#include "bench/fma_peak.hpp"
#include "bench/median_reporter.hpp"
#include "rl/agents/dqn.hpp"
#include "tensor/gemm.hpp"

namespace {

using orthorl::nn::ProjectionMode;
using Matrix = orthorl::MatrixRM<float>;

constexpr int kBatch = 128;   // N (the preset's batch_size)
constexpr int kObs = 4;       // O (CartPole)
constexpr int kHidden = 128;  // H (the preset's encoder_width)
constexpr int kActions = 2;   // A

// GEMM FLOPs of one update step (a multiply-add counts as two):
//   forward  = 2N (O H + H H + [H k] + k A)        ([H k] only when B exists; none: k = H)
//   backward = 2N (O H + 2 H H + [H k] + 2 k A)    (dW1 only, the observations need no grad;
//                                                   dW2 and dX2; dZ only, B is fixed;
//                                                   dW_head and dX_head)
//   step     = 2 forward (online and target) + backward
double dqn_step_flops(int k, ProjectionMode mode) {
  const double n = kBatch, o = kObs, h = kHidden, a = kActions;
  const double hk = mode == ProjectionMode::kNone ? 0.0 : h * k;
  const double forward = 2 * n * (o * h + h * h + hk + k * a);
  const double backward = 2 * n * (o * h + 2 * h * h + hk + 2 * k * a);
  return 2 * forward + backward;
}

struct Variant {
  int k;
  ProjectionMode mode;
};

constexpr std::array<Variant, 5> kVariants{{{1, ProjectionMode::kFixed},
                                            {2, ProjectionMode::kFixed},
                                            {4, ProjectionMode::kFixed},
                                            {8, ProjectionMode::kFixed},
                                            {kHidden, ProjectionMode::kNone}}};
constexpr double kFloorTarget = 1.5;

std::string variant_name(const Variant& v) {
  return "BM_DqnStep_" + orthorl::nn::to_string(v.mode) + "/k:" + std::to_string(v.k);
}
std::string gemms_name(const Variant& v) {
  return "BM_DqnGemms/" + orthorl::nn::to_string(v.mode) + "/k:" + std::to_string(v.k);
}

void add_flop_counter(benchmark::State& state, const Variant& v) {
  state.SetItemsProcessed(int64_t(state.iterations()) * kBatch);
  state.counters["GFLOP/s"] = benchmark::Counter(
      double(state.iterations()) * dqn_step_flops(v.k, v.mode) * 1e-9,
      benchmark::Counter::kIsRate);
}

// The agent of the cartpole-dqn preset at this bottleneck.
orthorl::rl::DqnExperiment preset(const Variant& v) {
  orthorl::rl::DqnExperiment c;
  c.network.projection = v.mode;
  c.network.k = v.k;
  return c;
}

// One iteration is one update on the same minibatch (the replay sampling is not timed), drawn
// from the agent's own buffer after 1000 env steps of the preset's epsilon-greedy play.
void bm_dqn_step(benchmark::State& state, Variant v) {
  orthorl::rl::DqnAgent agent(preset(v), 1);
  agent.start(1);
  while (agent.env_steps() < 1000) agent.iterate();
  orthorl::rl::ReplayBuffer::Batch batch;
  orthorl::Rng rng(2, orthorl::Rng::kStreamAgent);
  agent.buffer().sample(kBatch, rng, batch);
  for (int i = 0; i < 2; ++i) agent.update(batch);  // warm-up: the tape reaches its size
  for (auto _ : state) {
    double loss = agent.update(batch);
    benchmark::DoNotOptimize(loss);
  }
  add_flop_counter(state, v);
}

Matrix uniform_matrix(int rows, int cols, orthorl::Rng& rng) {
  Matrix m(rows, cols);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) m(i, j) = float(rng.uniform(-0.1, 0.1));
  return m;
}

// Exactly the GEMMs that dqn_step_flops counts, through orthorl::gemm as the step runs them,
// nothing else: two forwards (target, online), then the backward products (dW1 only; dW2, dX2;
// dZ when B exists; dW_head, dX_head).
void bm_dqn_gemms(benchmark::State& state, Variant v) {
  constexpr int n = kBatch, o = kObs;
  constexpr int h = kHidden, a = kActions;
  const bool projected = v.mode != ProjectionMode::kNone;
  const int k = v.k;
  orthorl::Rng rng(3);
  const Matrix obs = uniform_matrix(n, o, rng), w1 = uniform_matrix(o, h, rng);
  const Matrix w2 = uniform_matrix(h, h, rng), b = uniform_matrix(h, k, rng);
  const Matrix wh = uniform_matrix(k, a, rng), dq = uniform_matrix(n, a, rng);
  Matrix z1(n, h), z2(n, h), hk(n, k), q(n, a);  // activations
  Matrix dwh = Matrix::Zero(k, a), dhk = Matrix::Zero(n, k), dz2 = Matrix::Zero(n, h);
  Matrix dw2 = Matrix::Zero(h, h), dz1 = Matrix::Zero(n, h), dw1 = Matrix::Zero(o, h);
  // c (=|+=) op(x) op(y)
  auto mm = [](const Matrix& x, bool tx, const Matrix& y, bool ty, Matrix& c, bool accumulate) {
    using ConstMap = Eigen::Map<const Matrix>;
    orthorl::gemm<float>(ConstMap(x.data(), x.rows(), x.cols()), tx,
                         ConstMap(y.data(), y.rows(), y.cols()), ty,
                         Eigen::Map<Matrix>(c.data(), c.rows(), c.cols()), accumulate);
  };
  for (auto _ : state) {
    // Forward of the target and of the online network.
    for (int net = 0; net < 2; ++net) {
      mm(obs, false, w1, false, z1, false);
      mm(z1, false, w2, false, z2, false);
      if (projected) mm(z2, false, b, false, hk, false);
      mm(projected ? hk : z2, false, wh, false, q, false);
    }
    // Backward through the online network.
    mm(projected ? hk : z2, true, dq, false, dwh, true);
    if (projected) {
      mm(dq, false, wh, true, dhk, true);
      mm(dhk, false, b, true, dz2, true);
    } else {
      mm(dq, false, wh, true, dz2, true);
    }
    mm(z1, true, dz2, false, dw2, true);
    mm(dz2, false, w2, true, dz1, true);
    mm(obs, true, dz1, false, dw1, true);
    benchmark::DoNotOptimize(dw1.data());
    benchmark::ClobberMemory();
  }
  add_flop_counter(state, v);
}

}  // namespace

int main(int argc, char** argv) {
  // The peak first, then every variant with its GEMMs alone.
  orthorl::bench::register_fma_peak();
  for (const Variant& v : kVariants) {
    benchmark::RegisterBenchmark(variant_name(v).c_str(), bm_dqn_step, v)
        ->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(gemms_name(v).c_str(), bm_dqn_gemms, v)
        ->Unit(benchmark::kMicrosecond);
  }
  orthorl::bench::MedianReporter reporter(argc, argv);
  if (!orthorl::bench::run_benchmarks(argc, argv, reporter)) return 1;

  // Summary from the medians of this run: time, FLOPs, floor at peak, ratios to the floor.
  std::FILE* out = reporter.summary_stream();
  const double peak = orthorl::bench::report_fma_peak(reporter);
  std::fprintf(out,
               "GEMM FLOPs = 2 fwd + bwd, fwd = 2N(OH + HH + [Hk] + kA), "
               "bwd = 2N(OH + 2HH + [Hk] + 2kA), N=%d O=%d H=%d A=%d\n",
               kBatch, kObs, kHidden, kActions);
  std::fprintf(out, "%-12s %8s %8s %8s %9s %8s %9s %8s\n", "variant", "step us", "MFLOP", "GFLOP/s",
               "floor us", "x floor", "GEMMs us", "x floor");
  for (const Variant& v : kVariants) {
    const double sec = reporter.seconds(variant_name(v)), gemms = reporter.seconds(gemms_name(v));
    if (std::isnan(sec)) continue;  // filtered out
    const double flops = dqn_step_flops(v.k, v.mode);
    const double floor = flops / peak;
    std::fprintf(out, "%-12s %8.1f %8.3f %8.1f %9.1f %7.2fx %9.1f %7.2fx  %s\n",
                 variant_name(v).substr(std::string("BM_DqnStep_").size()).c_str(), sec * 1e6,
                 flops * 1e-6, flops / sec * 1e-9, floor * 1e6, sec / floor, gemms * 1e6,
                 gemms / floor, sec / floor <= kFloorTarget ? "within 1.5x" : "NOT within 1.5x");
  }
  return 0;
}
