#include "theory/low_rank_target.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>

namespace orthorl::theory {

Mat gaussian(int rows, int cols, Rng& rng) {
  Mat g(rows, cols);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) g(i, j) = rng.normal();
  return g;
}

LowRankTarget make_low_rank_target(int n, int d, int m, int r, bool whiten, Rng& rng) {
  ORTHORL_CHECK(r >= 1 && r <= std::min(m, d), "low-rank target: rank r = " + std::to_string(r) +
                                                   " with m = " + std::to_string(m) +
                                                   ", D = " + std::to_string(d) +
                                                   "; accepted: 1 <= r <= min(m, D)");
  ORTHORL_CHECK(n >= 1 && (!whiten || n >= d), "low-rank target: N = " + std::to_string(n) +
                                                   " states with D = " + std::to_string(d) +
                                                   "; accepted: N >= 1, and N >= D to whiten");
  LowRankTarget p;
  // Orthonormal factors and positive, well-separated singular values.
  p.u = linalg::thin_qr_q<double>(gaussian(m, r, rng));
  p.v = linalg::thin_qr_q<double>(gaussian(d, r, rng));
  p.s.resize(r);
  for (int i = 0; i < r; ++i) p.s(i) = 2.0 * std::pow(0.6, i) * (1.0 + 0.1 * rng.uniform());
  std::sort(p.s.data(), p.s.data() + r, std::greater<double>());
  p.theta = p.u * p.s.asDiagonal() * p.v.transpose();
  // Features, centred and whitened on request, and the realizable targets.
  p.phi = gaussian(n, d, rng);
  if (whiten) {
    p.phi.rowwise() -= p.phi.colwise().mean();
    p.phi = std::sqrt(double(n)) * linalg::thin_qr_q<double>(p.phi);
  }
  p.y = p.phi * p.theta.transpose();
  return p;
}

double eckart_young_tail(const LowRankTarget& p, int k) {
  double tail = 0;
  for (int i = std::max(k, 0); i < int(p.s.size()); ++i) tail += p.s(i) * p.s(i);
  return tail;
}

}  // namespace orthorl::theory
