// The effective rank of a batch of features, as the paper's appendix defines it (after Kumar et
// al. 2021's srank; shared/REFERENCES.md section 1).
//
// X (N, d): one feature vector per row (N = batch, d = feature width).
//   X~ = X - 1 mu^T, mu the batch mean of the rows
//   sigma_1 >= ... >= sigma_l the singular values of X~, l = min(N, d)
//   p_i = sigma_i / sum_j sigma_j
//   k_eff = min{k in 1..l : sum_{i<=k} p_i >= 1 - delta},  delta = 0.01
//   normalised = k_eff / k, k the bottleneck dimension (or the layer width without one), k >= d
// Features without variance (all rows equal, e.g. the zero matrix, or a single row) have no p to
// speak of: their k_eff is defined as 0, and so is the normalised rank. The centring subtracts
// the first row before averaging, so identical rows centre to exactly zero.
// Note that centring removes one direction: the d x d identity centres to rank d - 1, and even
// perfectly isotropic features reach at most ceil((1 - delta) d) (127 of 128).
// Computed in float64 whatever the input type.
#pragma once

#include <span>

#include "tensor/tensor.hpp"

namespace orthorl::rl {

inline constexpr double kEffectiveRankDelta = 0.01;

struct EffectiveRank {
  int k_eff = 0;          // min{k : sum_{i<=k} p_i >= 1 - delta}; 0 without variance
  int k = 0;              // the dimension it is normalised by
  double normalized = 0;  // k_eff / k, in [0, 1]
};

// k_eff from singular values in descending order (non-negative, finite).
int effective_rank_of_singular_values(std::span<const double> sigma,
                                      double delta = kEffectiveRankDelta);

// The effective rank of features x (N, d), normalised by k (k >= d). Throws on an empty or
// non-finite x, k < d, or delta outside (0, 1).
template <typename T>
EffectiveRank effective_rank(const Eigen::Ref<const MatrixRM<T>>& x, int k,
                             double delta = kEffectiveRankDelta);

// The same for a 2-D tensor (N, d).
template <typename T>
EffectiveRank effective_rank(const TensorT<T>& x, int k, double delta = kEffectiveRankDelta) {
  ORTHORL_CHECK(x.rank() == 2, "effective_rank: features of shape " + x.shape().str() +
                                   "; expected a matrix (N, d)");
  return effective_rank<T>(x.mat(), k, delta);
}

}  // namespace orthorl::rl
