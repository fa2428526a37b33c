// LowRankTarget: a linearly realizable regression problem (Assumption 1 of the paper),
// V*(s) = Theta* phi(s) with rank(Theta*) = r, observed on N sampled states.
// Shapes: N states, D feature width, m outputs, r = rank(Theta*).
// Row convention: one state per row, so the targets are Y = Phi Theta*^T.
#pragma once

#include "tensor/linalg.hpp"
#include "tensor/rng.hpp"

namespace orthorl::theory {

using Mat = linalg::Mat<double>;
using Vec = linalg::Vec<double>;

// The Rng stream of the theory checks' sampled states and targets (parameters use
// Rng::kStreamInit and bases Rng::kStreamProjection of the same seed).
constexpr uint64_t kStreamData = 3;

struct LowRankTarget {
  Mat theta;  // Theta* (m, D) = U diag(s) V^T
  Mat u;      // U_r (m, r), orthonormal columns
  Vec s;      // Sigma_r (r), positive, descending
  Mat v;      // V_r (D, r), orthonormal columns
  Mat phi;    // Phi (N, D), the features of one state per row
  Mat y;      // Y (N, m) = Phi Theta*^T
};

// Random orthonormal factors (QR of Gaussians), singular values 2 * 0.6^i with 10% jitter, and
// Gaussian features; with whiten, Phi = sqrt(N) Q with Q the orthonormal factor of the
// column-centred features, so Phi has zero column means and Phi^T Phi / N = I (then no bias
// term can lower the error of a rank-k map below the tail below).
LowRankTarget make_low_rank_target(int n, int d, int m, int r, bool whiten, Rng& rng);

// The Eckart-Young tail sum_{i > k} sigma_i(Theta*)^2: the least mean squared error per state,
// (1/N) ||Y - Yhat||_F^2, of any map of rank <= k (plus any bias) when Phi is whitened.
double eckart_young_tail(const LowRankTarget& p, int k);

// A (rows, cols) matrix of independent standard normal entries.
Mat gaussian(int rows, int cols, Rng& rng);

}  // namespace orthorl::theory
