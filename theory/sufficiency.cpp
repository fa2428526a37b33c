#include "theory/sufficiency.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "nn/mlp.hpp"
#include "theory/bottleneck_net.hpp"
#include "theory/low_rank_target.hpp"

namespace orthorl::theory {

namespace {

constexpr double kExactTolerance = 1e-10;  // float64, max abs error over states and outputs
constexpr double kTailTolerance = 1e-8;    // relative gap between least squares and the tail

// The paper's factors for width k, truncated to q = min(k, r): U* = [L 0] (m, k) and
// A* = [R; 0] (k, D) with L = U_q S_q^1/2, R = S_q^1/2 V_q^T.
struct Factors {
  Mat u_star;  // (m, k)
  Mat a_star;  // (k, D)
};

Factors paper_factors(const LowRankTarget& p, int k) {
  const int q = std::min<int>(k, p.s.size());
  const Vec root = p.s.head(q).cwiseSqrt();
  Factors f{Mat::Zero(p.u.rows(), k), Mat::Zero(k, p.v.rows())};
  f.u_star.leftCols(q) = p.u.leftCols(q) * root.asDiagonal();
  f.a_star.topRows(q) = root.asDiagonal() * p.v.leftCols(q).transpose();
  return f;
}

// Output (N, m) of the network H(B^T W* phi) for a head, W* = B A*, through the tape.
template <typename Head>
Mat network_output(const LowRankTarget& p, const nn::OrthoProjectionT<double>& proj,
                   const Factors& f, Head head) {
  BottleneckNetT<double, Head> net;
  Rng unused(0);
  const int d = int(p.phi.cols());
  net.encoder = nn::LinearT<double>(d, d, nn::Init::kZeros, unused);
  net.projection = proj;
  net.head = std::move(head);
  // nn::Linear computes z = phi W + b: its (in, out) weight is the paper's W*^T = A*^T B^T.
  net.encoder.weight.value.mat() = f.a_star.transpose() * proj.basis.value.mat().transpose();
  const Tensor64 phi = Tensor64::from_matrix(p.phi);
  Tape<double> tape;
  return tape.value(net.forward(tape, tape.leaf(phi))).mat();
}

// A linear head h -> U* h: weight U*^T (k, m), bias 0.
nn::LinearT<double> linear_head(const Factors& f) {
  Rng unused(0);
  nn::LinearT<double> head(int(f.u_star.cols()), int(f.u_star.rows()), nn::Init::kZeros, unused);
  head.weight.value.mat() = f.u_star.transpose();
  return head;
}

// A ReLU MLP k -> 2k -> 2k -> m realising h -> U* h: [I, -I] splits h into relu(h) and relu(-h),
// the inner layer is the identity on them, and [U*^T; -U*^T] recombines U* h.
nn::MLPT<double> relu_head(const Factors& f) {
  const int k = int(f.u_star.cols()), m = int(f.u_star.rows());
  Rng unused(0);
  nn::MLPT<double> head({k, 2 * k, 2 * k, m}, nn::Activation::kReLU, nn::Init::kZeros, unused);
  Mat split(k, 2 * k);
  split << Mat::Identity(k, k), -Mat::Identity(k, k);
  Mat join(2 * k, m);
  join << f.u_star.transpose(), -f.u_star.transpose();
  head.layers[0].weight.value.mat() = split;
  head.layers[1].weight.value.mat() = Mat::Identity(2 * k, 2 * k);
  head.layers[2].weight.value.mat() = join;
  return head;
}

}  // namespace

Check sufficiency(const SufficiencyConfig& cfg) {
  ORTHORL_CHECK(cfg.k_min >= 1 && cfg.k_min <= cfg.k_max && cfg.k_max <= cfg.d,
                "sufficiency: widths k = " + std::to_string(cfg.k_min) + ".." +
                    std::to_string(cfg.k_max) + " with D = " + std::to_string(cfg.d) +
                    "; accepted: 1 <= k_min <= k_max <= D");
  Rng data_rng(cfg.seed, kStreamData), basis_rng(cfg.seed, Rng::kStreamProjection);
  const LowRankTarget p = make_low_rank_target(cfg.n, cfg.d, cfg.m, cfg.r, false, data_rng);
  std::vector<double> ks, err_linear, err_relu, err_factor;
  for (int k = cfg.k_min; k <= cfg.k_max; ++k) {
    const nn::OrthoProjectionT<double> proj(cfg.d, k, cfg.mode, nn::ProjectionInit::kQr, basis_rng);
    const Factors f = paper_factors(p, k);
    // The network's outputs against the targets Theta* phi computed directly.
    ks.push_back(k);
    err_linear.push_back((network_output(p, proj, f, linear_head(f)) - p.y).cwiseAbs().maxCoeff());
    err_relu.push_back((network_output(p, proj, f, relu_head(f)) - p.y).cwiseAbs().maxCoeff());
    err_factor.push_back((f.u_star * f.a_star - p.theta).cwiseAbs().maxCoeff());
  }
  Check c;
  c.name = "sufficiency";
  c.claim = "k >= r: H(B^T W* phi) with W* = B A* realises Theta* phi for k = " +
            std::to_string(cfg.k_min) + ".." + std::to_string(cfg.k_max) +
            ", r = " + std::to_string(cfg.r) +
            ", linear and ReLU-MLP heads (max abs error, float64)";
  c.value = std::max(*std::max_element(err_linear.begin(), err_linear.end()),
                     *std::max_element(err_relu.begin(), err_relu.end()));
  c.tolerance = kExactTolerance;
  c.ok = holds(c.value, c.tolerance, c.relation);
  c.figures = {
      {"max_error_linear_head", *std::max_element(err_linear.begin(), err_linear.end())},
      {"max_error_relu_head", *std::max_element(err_relu.begin(), err_relu.end())},
      {"max_error_U*A*_vs_Theta*", *std::max_element(err_factor.begin(), err_factor.end())},
      {"max_abs_target", p.y.cwiseAbs().maxCoeff()}};
  c.series = {{"k", ks},
              {"error_linear_head", err_linear},
              {"error_relu_head", err_relu},
              {"error_factorization", err_factor}};
  return c;
}

namespace {

// The least (1/N) ||Y - Phi M U^T||_F^2 over M (D, k), U (m, k), by alternating least squares
// from a random M: U^T = (X^T X)^-1 X^T Y with X = Phi M, then
// M = (Phi^T Phi)^-1 Phi^T Y U (U^T U)^-1. No SVD is involved.
double least_squares_error(const LowRankTarget& p, int k, int iterations, Rng& rng) {
  const Mat& phi = p.phi;
  const Mat& y = p.y;
  const Eigen::LDLT<Mat> gram(phi.transpose() * phi);
  const Mat phi_t_y = phi.transpose() * y;  // (D, m)
  Mat m = gaussian(int(phi.cols()), k, rng);
  Mat ut;  // U^T (k, m)
  for (int it = 0; it < iterations; ++it) {
    const Mat x = phi * m;
    ut = (x.transpose() * x).ldlt().solve(x.transpose() * y);
    const Mat u = ut.transpose();
    m = gram.solve(phi_t_y * u) * (u.transpose() * u).inverse();
  }
  return (y - phi * m * ut).squaredNorm() / double(phi.rows());
}

}  // namespace

Check eckart_young(const SufficiencyConfig& cfg) {
  ORTHORL_CHECK(cfg.r >= 2, "eckart_young: r = " + std::to_string(cfg.r) +
                                "; accepted: r >= 2 (there must be a width k < r)");
  Rng data_rng(cfg.seed, kStreamData), basis_rng(cfg.seed, Rng::kStreamProjection);
  Rng als_rng(cfg.seed, Rng::kStreamInit);
  const LowRankTarget p = make_low_rank_target(cfg.n, cfg.d, cfg.m, cfg.r, cfg.whiten, data_rng);
  const double n = double(cfg.n);
  std::vector<double> ks, tails, ls, net, gaps;
  for (int k = 1; k < cfg.r; ++k) {
    // Analytic: the tail. Brute force: least squares. And the truncated construction run
    // through the network, which reaches the tail.
    const nn::OrthoProjectionT<double> proj(cfg.d, k, cfg.mode, nn::ProjectionInit::kQr, basis_rng);
    const Factors f = paper_factors(p, k);
    ks.push_back(k);
    tails.push_back(eckart_young_tail(p, k));
    ls.push_back(least_squares_error(p, k, cfg.als_iterations, als_rng));
    net.push_back((network_output(p, proj, f, linear_head(f)) - p.y).squaredNorm() / n);
    gaps.push_back(std::abs(ls.back() - tails.back()) / tails.back());
  }
  double net_gap = 0;
  for (size_t i = 0; i < ks.size(); ++i)
    net_gap = std::max(net_gap, std::abs(net[i] - tails[i]) / tails[i]);
  const double min_ls = *std::min_element(ls.begin(), ls.end());
  Check c;
  c.name = "eckart_young";
  c.claim =
      "k < r: the least mean squared error of a k-dim bottleneck (least squares) equals "
      "the Eckart-Young tail sum_{i>k} sigma_i^2 > 0 (max relative gap; the network "
      "reaches it too)";
  c.value = *std::max_element(gaps.begin(), gaps.end());
  c.tolerance = kTailTolerance;
  c.ok = holds(c.value, c.tolerance, c.relation) && net_gap <= kTailTolerance && min_ls > 0;
  c.figures = {{"max_relative_gap_least_squares", c.value},
               {"max_relative_gap_network", net_gap},
               {"min_least_squares_error", min_ls}};
  c.series = {{"k", ks}, {"eckart_young_tail", tails}, {"least_squares", ls}, {"network", net}};
  return c;
}

}  // namespace orthorl::theory
