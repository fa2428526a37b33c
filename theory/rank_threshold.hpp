// Check 6 of issue 3, the synthetic counterpart of the paper's recovery threshold in k:
// linearly realizable targets of rank r with m outputs, the bottlenecked network
// H(B^T W phi) (fixed orthonormal B, linear head) trained by gradient descent for each
// k = 1..2r. The final loss is ~0 exactly when k >= r; below r it stops at the
// Eckart-Young tail, the least loss any k-dimensional bottleneck can reach.
// Legend: N states, D feature width, m outputs, r = rank(Theta*), k bottleneck width.
#pragma once

#include <cstdint>

#include "theory/check.hpp"

namespace orthorl::theory {

struct RankThresholdConfig {
  int n = 128;       // states N (features whitened)
  int d = 16;        // feature width D
  int m = 8;         // outputs m
  int r = 3;         // rank of Theta*; widths k = 1..2r are trained
  int steps = 3000;  // gradient steps per width
  double lr = 0.2;   // step size
  double noise = 0;  // standard deviation of noise added to the targets (0: realizable)
  uint64_t seed = 6;
};

Check rank_threshold(const RankThresholdConfig& cfg = {});

}  // namespace orthorl::theory
