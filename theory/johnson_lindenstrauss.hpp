// Check 5 of issue 3: Johnson-Lindenstrauss for the scaled random orthonormal projection
// f(x) = sqrt(D/k) B^T x, B drawn by nn::OrthoProjection (QR init). For N points the lemma
// (Dasgupta and Gupta, 2003, Lemma 2.2, with a union bound over the N (N - 1) / 2 pairs) gives
//   P(every pair keeps (1 - eps) |x - y|^2 <= |f(x) - f(y)|^2 <= (1 + eps) |x - y|^2)
//     >= 1 - N (N - 1) / 2 [exp(k/2 (eps + ln(1 - eps))) + exp(k/2 (ln(1 + eps) - eps))].
// The check draws B many times and holds the observed frequency against that bound, and
// reports the empirical maximum distortion max_pairs | |f(x) - f(y)|^2 / |x - y|^2 - 1 | against k.
#pragma once

#include <cstdint>
#include <vector>

#include "theory/check.hpp"

namespace orthorl::theory {

struct JlConfig {
  int d = 256;                              // ambient width D
  int points = 10;                          // N points, N (N - 1) / 2 pairs
  double eps = 0.5;                         // distortion of squared distances allowed, < 1
  std::vector<int> ks{8, 16, 32, 64, 128};  // widths; the bound is tested at each
  int trials = 100;                         // independent draws of B per width
  double scale = 1.0;                       // multiplies sqrt(D / k) (1: the lemma's map)
  uint64_t seed = 5;
};

// The lemma's lower bound on P(all pairs within eps), which may be negative (vacuous).
// Series lemma_eps_at_half: the eps at which the bound reaches 1/2 (NaN where it never does).
double jl_lower_bound(int k, int points, double eps);

Check johnson_lindenstrauss(const JlConfig& cfg = {});

}  // namespace orthorl::theory
