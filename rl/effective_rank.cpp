#include "rl/effective_rank.hpp"

#include <cmath>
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
  // Singular values, descending, and the mass rule.
  const linalg::Vec<double> sigma = linalg::singular_values<double>(c);
  EffectiveRank out;
  out.k_eff = effective_rank_of_singular_values(
      std::span<const double>(sigma.data(), size_t(sigma.size())), delta);
  out.k = k;
  out.normalized = double(out.k_eff) / double(k);
  return out;
}

template EffectiveRank effective_rank<float>(const Eigen::Ref<const MatrixRM<float>>&, int, double);
template EffectiveRank effective_rank<double>(const Eigen::Ref<const MatrixRM<double>>&, int,
                                              double);

}  // namespace orthorl::rl
