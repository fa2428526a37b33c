// This CPU's single-core fp32 peak, measured with a loop of independent fused multiply-adds.
//
// Each of kFmaAccumulators registers (AVX-512: 16 floats each, AVX2: 8) is updated by
// acc = acc * a + b in turn; with more independent chains than FMA latency x FMA ports
// (Zen 5: 4 cycles x 2 ports) the pipes never wait, so the rate is the core's peak.
// The accumulators converge to b / (1 - a), far from overflow and denormals.
#pragma once

#include <benchmark/benchmark.h>
#include <immintrin.h>

#include <cstdint>
#include <cstdio>

#include "bench/median_reporter.hpp"

namespace orthorl::bench {

constexpr int kFmaAccumulators = 16;
constexpr int kFmaInnerSteps = 4096;

#if defined(__AVX512F__)
constexpr int kFmaLanes = 16;
constexpr const char* kFmaPeakName = "BM_FmaPeak_avx512";
#elif defined(__AVX2__) && defined(__FMA__)
constexpr int kFmaLanes = 8;
constexpr const char* kFmaPeakName = "BM_FmaPeak_avx2";
#else
constexpr int kFmaLanes = 1;
constexpr const char* kFmaPeakName = "BM_FmaPeak_scalar";
#endif

// Floating-point operations of one call of fma_chains (an FMA counts as two).
constexpr double kFmaFlopsPerCall = 2.0 * kFmaLanes * kFmaAccumulators * kFmaInnerSteps;

// kFmaInnerSteps rounds of one FMA on every accumulator; returns their sum so nothing is dead.
inline float fma_chains(float a, float b) {
#if defined(__AVX512F__)
  __m512 acc[kFmaAccumulators];
  const __m512 va = _mm512_set1_ps(a), vb = _mm512_set1_ps(b);
  for (int j = 0; j < kFmaAccumulators; ++j) acc[j] = _mm512_set1_ps(float(j));
  for (int i = 0; i < kFmaInnerSteps; ++i)
    for (int j = 0; j < kFmaAccumulators; ++j) acc[j] = _mm512_fmadd_ps(acc[j], va, vb);
  for (int j = 1; j < kFmaAccumulators; ++j) acc[0] = _mm512_add_ps(acc[0], acc[j]);
  // Stored and summed by hand: GCC 12's _mm512_reduce_add_ps warns inside its own header.
  alignas(64) float lanes[16];
  _mm512_store_ps(lanes, acc[0]);
  float s = 0;
  for (float v : lanes) s += v;
  return s;
#elif defined(__AVX2__) && defined(__FMA__)
  __m256 acc[kFmaAccumulators];
  const __m256 va = _mm256_set1_ps(a), vb = _mm256_set1_ps(b);
  for (int j = 0; j < kFmaAccumulators; ++j) acc[j] = _mm256_set1_ps(float(j));
  for (int i = 0; i < kFmaInnerSteps; ++i)
    for (int j = 0; j < kFmaAccumulators; ++j) acc[j] = _mm256_fmadd_ps(acc[j], va, vb);
  for (int j = 1; j < kFmaAccumulators; ++j) acc[0] = _mm256_add_ps(acc[0], acc[j]);
  alignas(32) float lanes[8];
  _mm256_store_ps(lanes, acc[0]);
  float s = 0;
  for (float v : lanes) s += v;
  return s;
#else
  float acc[kFmaAccumulators];
  for (int j = 0; j < kFmaAccumulators; ++j) acc[j] = float(j);
  for (int i = 0; i < kFmaInnerSteps; ++i)
    for (int j = 0; j < kFmaAccumulators; ++j) acc[j] = acc[j] * a + b;
  float s = 0;
  for (float v : acc) s += v;
  return s;
#endif
}

// The peak as a benchmark: one iteration is one call; the counter is in FLOP/s.
inline void bm_fma_peak(benchmark::State& state) {
  float a = 0.999f, b = 1e-3f;
  benchmark::DoNotOptimize(a);
  benchmark::DoNotOptimize(b);
  for (auto _ : state) {
    float s = fma_chains(a, b);
    benchmark::DoNotOptimize(s);
  }
  state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(kFmaFlopsPerCall));
  state.counters["GFLOP/s"] = benchmark::Counter(
      double(state.iterations()) * kFmaFlopsPerCall * 1e-9, benchmark::Counter::kIsRate);
}

// Registers the peak's benchmark; called first, so that it runs before the ones it rates.
inline void register_fma_peak() {
  benchmark::RegisterBenchmark(kFmaPeakName, bm_fma_peak)->Unit(benchmark::kMicrosecond);
}

// This run's peak in FLOP/s, from its median, printed as the first line of the summary.
inline double report_fma_peak(const MedianReporter& reporter) {
  const double peak = kFmaFlopsPerCall / reporter.seconds(kFmaPeakName);
  std::fprintf(reporter.summary_stream(), "\nsingle-core fp32 peak (%s): %.1f GFLOP/s\n",
               kFmaPeakName, peak * 1e-9);
  return peak;
}

}  // namespace orthorl::bench
