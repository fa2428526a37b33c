// The bottleneck diagnostics of one evaluation: rl::diagnose() (the effective rank of h and the
// mean norms of z and h) on the largest feature batch an evaluation keeps.
// R = feature rows (kMaxFeatureRows), D = encoder width (128, the Classic Control presets'),
// k = bottleneck width; the baseline (projection none) has h = z, k = D.
// BM_Diagnose/k:<k>: z (R, D) is ReLU(N(0, 1)) as the encoder's last ReLU gives, h = z B with an
// orthonormal B (D, k), or h = z at k = D. A run calls diagnose() once per evaluation (100 in
// the presets), on at most R rows, so 100 x the time here bounds the diagnostics' cost per run.
// BM_Gram_<way>: the baseline's Gram matrix C^T C of the centred features C (R, D) in float64,
// the step that dominates diagnose() at k = D: as a general product, and as the symmetric rank
// update of its lower triangle (mirrored) that effective_rank() computes.
#include <benchmark/benchmark.h>

#include <cstdio>

#include "bench/median_reporter.hpp"
#include "rl/core/evaluator.hpp"
#include "tensor/linalg.hpp"
#include "tensor/rng.hpp"

namespace {

using orthorl::MatrixRM;
using orthorl::Rng;

constexpr int kRows = orthorl::rl::kMaxFeatureRows;
constexpr int kWidth = 128;
constexpr int kEvaluations = 100;

// An evaluation's features: z (R, D) and h (R, k).
orthorl::rl::Evaluation features(int k) {
  Rng rng(7);
  orthorl::rl::Evaluation e;
  e.z.resize(kRows, kWidth);
  for (Eigen::Index i = 0; i < e.z.size(); ++i) e.z.data()[i] = std::max(0.0f, float(rng.normal()));
  if (k == kWidth) {
    e.h = e.z;
    return e;
  }
  orthorl::linalg::Mat<double> g(kWidth, k);
  for (Eigen::Index i = 0; i < g.size(); ++i) g.data()[i] = rng.normal();
  const MatrixRM<float> b = orthorl::linalg::thin_qr_q<double>(g).cast<float>();
  e.h = e.z * b;
  return e;
}

void BM_Diagnose(benchmark::State& state) {
  const orthorl::rl::Evaluation e = features(int(state.range(0)));
  for (auto _ : state) {
    const orthorl::rl::FeatureDiagnostics d = orthorl::rl::diagnose(e);
    benchmark::DoNotOptimize(d);
  }
  state.SetItemsProcessed(state.iterations() * kRows);
}
BENCHMARK(BM_Diagnose)
    ->ArgName("k")
    ->Arg(1)
    ->Arg(2)
    ->Arg(4)
    ->Arg(8)
    ->Arg(kWidth)
    ->Unit(benchmark::kMicrosecond);

// The centred baseline features in float64, as effective_rank() centres them.
orthorl::linalg::Mat<double> centred() {
  orthorl::linalg::Mat<double> c = features(kWidth).z.cast<double>();
  const Eigen::RowVectorXd first = c.row(0);
  c.rowwise() -= first;
  const Eigen::RowVectorXd mean = c.colwise().mean();
  c.rowwise() -= mean;
  return c;
}

void BM_Gram_product(benchmark::State& state) {
  const orthorl::linalg::Mat<double> c = centred();
  for (auto _ : state) {
    const orthorl::linalg::Mat<double> gram = c.transpose() * c;
    benchmark::DoNotOptimize(gram.data());
  }
}
BENCHMARK(BM_Gram_product)->Unit(benchmark::kMicrosecond);

void BM_Gram_rank_update(benchmark::State& state) {
  const orthorl::linalg::Mat<double> c = centred();
  for (auto _ : state) {
    orthorl::linalg::Mat<double> lower = orthorl::linalg::Mat<double>::Zero(kWidth, kWidth);
    lower.selfadjointView<Eigen::Lower>().rankUpdate(c.transpose());
    const orthorl::linalg::Mat<double> gram = lower.selfadjointView<Eigen::Lower>();
    benchmark::DoNotOptimize(gram.data());
  }
}
BENCHMARK(BM_Gram_rank_update)->Unit(benchmark::kMicrosecond);

}  // namespace

int main(int argc, char** argv) {
  orthorl::bench::MedianReporter reporter(argc, argv);
  if (!orthorl::bench::run_benchmarks(argc, argv, reporter)) return 1;
  // The bound per run: every evaluation at the full feature batch.
  std::FILE* out = reporter.summary_stream();
  std::fprintf(out, "\ndiagnostics per run (%d evaluations of %d rows, an upper bound):\n",
               kEvaluations, kRows);
  for (int k : {1, 2, 4, 8, kWidth}) {
    const double s = reporter.seconds("BM_Diagnose/k:" + std::to_string(k));
    std::fprintf(out, "  k = %3d%s  %8.1f ms\n", k, k == kWidth ? " (none)" : "       ",
                 1e3 * kEvaluations * s);
  }
  std::fprintf(out, "Gram matrix (%d x %d) of the baseline: product %.0f us, rank update %.0f us\n",
               kWidth, kWidth, 1e6 * reporter.seconds("BM_Gram_product"),
               1e6 * reporter.seconds("BM_Gram_rank_update"));
  return 0;
}
