#include "rl/core/effective_rank.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>
#include <string>

#include "tensor/linalg.hpp"

namespace orthorl::rl {

int effective_rank_of_singular_values(std::span<const double> sigma, double delta) {
  ORTHORL_CHECK(delta > 0 && delta < 1, "effective_rank: delta = " + std::to_string(delta) +
                                            "; expected a value in (0, 1)");
  double total = 0;
  for (size_t i = 0; i < sigma.size(); ++i) {
    ORTHORL_CHECK(std::isfinite(sigma[i]) && sigma[i] >= 0,
                  "effective_rank: singular value " + std::to_string(sigma[i]) +
                      "; expected finite non-negative values");
    ORTHORL_CHECK(i == 0 || sigma[i] <= sigma[i - 1],
                  "effective_rank: singular values are not in descending order at index " +
                      std::to_string(i));
    total += sigma[i];
  }
  // No variance: no direction carries any mass.
  if (total == 0) return 0;
  // The first k whose cumulative mass sum_{i<=k} sigma_i / total reaches 1 - delta.
  double cumulative = 0;
  for (size_t i = 0; i < sigma.size(); ++i) {
    cumulative += sigma[i];
    if (cumulative / total >= 1 - delta) return int(i + 1);
  }
  return int(sigma.size());
}

template <typename T>
EffectiveRank effective_rank(const Eigen::Ref<const MatrixRM<T>>& x, int k, double delta) {
  const auto shape = "(" + std::to_string(x.rows()) + "," + std::to_string(x.cols()) + ")";
  ORTHORL_CHECK(x.rows() > 0 && x.cols() > 0,
                "effective_rank: features " + shape + " are empty; expected N >= 1 rows of d >= 1");
  ORTHORL_CHECK(k >= x.cols(), "effective_rank: k = " + std::to_string(k) + " for features " +
                                   shape +
                                   "; expected k >= d (the bottleneck dimension or the "
                                   "layer width)");
  ORTHORL_CHECK(x.allFinite(), "effective_rank: features " + shape +
                                   " hold NaN or infinity; expected finite values");
  // Centre in float64: subtract the first row, then the mean of the differences.
  linalg::Mat<double> c = x.template cast<double>();
  const Eigen::RowVectorXd first = c.row(0);
  c.rowwise() -= first;
  const Eigen::RowVectorXd mean = c.colwise().mean();
  c.rowwise() -= mean;
  // Singular values, descending: the square roots of the eigenvalues of the smaller Gram matrix
  // (d x d, or N x N when N < d), which the self-adjoint solver finds robustly at any size and
  // in O(N d^2). (Eigen 3.4's BDCSVD indexes out of range in its deflation step on some inputs.)
  // The Gram matrix is a symmetric rank update of its lower triangle, mirrored: half the
  // multiply-adds of a general product, since at the baseline's width (d = 128) it is most of
  // an evaluation's diagnostics.
  const bool tall = c.rows() >= c.cols();
  const Eigen::Index m = tall ? c.cols() : c.rows();
  linalg::Mat<double> lower = linalg::Mat<double>::Zero(m, m);
  if (tall) {
    lower.selfadjointView<Eigen::Lower>().rankUpdate(c.transpose());
  } else {
    lower.selfadjointView<Eigen::Lower>().rankUpdate(c);
  }
  const linalg::Mat<double> gram = lower.selfadjointView<Eigen::Lower>();
  const linalg::Vec<double> lambda = linalg::sym_eigenvalues<double>(gram);  // ascending
  std::vector<double> sigma(size_t(lambda.size()));
  for (Eigen::Index i = 0; i < lambda.size(); ++i)
    sigma[size_t(lambda.size() - 1 - i)] = std::sqrt(std::max(0.0, lambda[i]));
  // Rounding can leave tiny equal eigenvalues out of order by an ulp: keep the sequence sorted.
  std::sort(sigma.begin(), sigma.end(), std::greater<>());
  EffectiveRank out;
  out.k_eff = effective_rank_of_singular_values(sigma, delta);
  out.k = k;
  out.normalized = double(out.k_eff) / double(k);
  return out;
}

template EffectiveRank effective_rank<float>(const Eigen::Ref<const MatrixRM<float>>&, int, double);
template EffectiveRank effective_rank<double>(const Eigen::Ref<const MatrixRM<double>>&, int,
                                              double);

}  // namespace orthorl::rl
