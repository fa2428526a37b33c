#include "theory/rank_threshold.hpp"

#include <algorithm>
#include <cmath>

#include "autograd/ops.hpp"
#include "theory/bottleneck_net.hpp"
#include "theory/low_rank_target.hpp"

namespace orthorl::theory {

namespace {

constexpr double kZeroLoss = 1e-6;   // relative final loss that counts as ~0
constexpr double kTailMatch = 1e-3;  // below r: relative distance to the Eckart-Young tail
constexpr int kCurvePoints = 100;    // loss-curve samples kept per width, for plots

using Net = BottleneckNetT<double, nn::LinearT<double>>;

// Relative loss mse / mean(y^2) along gradient descent, sampled every `every` steps and at end.
std::vector<double> train(Net& net, const Tensor64& phi, const Tensor64& y, int steps, double lr,
                          int every) {
  const double scale = y.array().square().mean();
  nn::SgdT<double> sgd(nn::parameters<double>(net), lr);
  Tape<double> tape;
  std::vector<double> curve;
  for (int t = 0; t <= steps; ++t) {
    nn::zero_grad(sgd.params);
    tape.clear();
    const Var loss = autograd::mse(tape, net.forward(tape, tape.leaf(phi)), tape.leaf(y));
    if (t % every == 0 || t == steps) curve.push_back(tape.value(loss)[0] / scale);
    if (t == steps) break;
    tape.backward(loss);
    sgd.step();
  }
  return curve;
}

}  // namespace

Check rank_threshold(const RankThresholdConfig& cfg) {
  ORTHORL_CHECK(2 * cfg.r <= cfg.d, "rank_threshold: r = " + std::to_string(cfg.r) +
                                        " with D = " + std::to_string(cfg.d) +
                                        "; accepted: 2 r <= D (widths go up to 2 r)");
  Rng data_rng(cfg.seed, kStreamData);
  const LowRankTarget p = make_low_rank_target(cfg.n, cfg.d, cfg.m, cfg.r, true, data_rng);
  // Targets: realizable, plus noise on request.
  const Mat noisy = p.y + cfg.noise * gaussian(cfg.n, cfg.m, data_rng);
  const Tensor64 phi = Tensor64::from_matrix(p.phi), y = Tensor64::from_matrix(noisy);
  const double total = p.s.squaredNorm();  // sum_i sigma_i^2 = mean_s ||y(s)||^2 when whitened
  const int every = std::max(1, cfg.steps / kCurvePoints);
  Check c;
  std::vector<double> ks, final_loss, tail;
  double worst_above = 0, worst_below_gap = 0, least_below = 1e300;
  for (int k = 1; k <= 2 * cfg.r; ++k) {
    // A fresh network of width k: W, fixed orthonormal B, linear head.
    Rng init(cfg.seed, Rng::kStreamInit), basis_rng(cfg.seed, Rng::kStreamProjection);
    Net net;
    net.encoder = nn::LinearT<double>(cfg.d, cfg.d, nn::Init::kLecunNormal, init);
    net.projection = nn::OrthoProjectionT<double>(cfg.d, k, nn::ProjectionMode::kFixed,
                                                  nn::ProjectionInit::kQr, basis_rng);
    net.head = nn::LinearT<double>(k, cfg.m, nn::Init::kXavierUniform, init);
    const std::vector<double> curve = train(net, phi, y, cfg.steps, cfg.lr, every);
    // Its final loss against the least loss of width k (both relative to mean y^2).
    ks.push_back(k);
    final_loss.push_back(curve.back());
    tail.push_back(eckart_young_tail(p, k) / total);
    c.series.push_back({"loss_k" + std::to_string(k), curve});
    if (k >= cfg.r) worst_above = std::max(worst_above, curve.back());
    if (k < cfg.r) {
      worst_below_gap =
          std::max(worst_below_gap, std::abs(curve.back() - tail.back()) / tail.back());
      least_below = std::min(least_below, curve.back());
    }
  }
  std::vector<double> steps_axis;
  for (int t = 0; t <= cfg.steps; t += every) steps_axis.push_back(t);
  if (int(steps_axis.back()) != cfg.steps) steps_axis.push_back(cfg.steps);
  c.name = "rank_threshold";
  c.claim = "GD on H(B^T W phi), k = 1.." + std::to_string(2 * cfg.r) +
            ", rank r = " + std::to_string(cfg.r) +
            ": final loss/mean(y^2) ~0 for every k >= r (max shown); "
            "for k < r it stays at the Eckart-Young tail (within 0.1%)";
  c.value = worst_above;
  c.tolerance = kZeroLoss;
  c.ok = holds(c.value, c.tolerance, c.relation) && worst_below_gap <= kTailMatch &&
         least_below > kZeroLoss;
  c.figures = {{"max_loss_k_ge_r", worst_above},
               {"min_loss_k_lt_r", least_below},
               {"max_relative_gap_to_tail_k_lt_r", worst_below_gap},
               {"rank", double(cfg.r)}};
  c.series.insert(c.series.begin(), {{"k", ks},
                                     {"final_loss", final_loss},
                                     {"eckart_young_tail", tail},
                                     {"curve_step", steps_axis}});
  return c;
}

}  // namespace orthorl::theory
