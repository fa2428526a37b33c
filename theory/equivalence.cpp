#include "theory/equivalence.hpp"

#include <algorithm>
#include <numeric>

#include "theory/finite_difference.hpp"

namespace orthorl::theory {

namespace {

constexpr double kEquivalenceTolerance = 1e-9;  // float64 drift allowed over T steps
constexpr double kChainRuleTolerance = 1e-12;   // one gradient, float64 rounding only
constexpr double kFdTolerance = 1e-6;           // central differences, h = 1e-6

double max_of(const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); }

std::vector<double> steps_axis(size_t n) {
  std::vector<double> s(n);
  std::iota(s.begin(), s.end(), 0.0);
  return s;
}

// [dW; db] of a linear layer's gradient, (in + 1, out).
template <typename T>
Mat affine_grad(const nn::LinearT<T>& l) {
  Mat g(l.in_features() + 1, l.out_features());
  g.topRows(l.in_features()) = l.weight.grad.mat().template cast<double>();
  g.row(l.in_features()) = l.bias.grad.mat().template cast<double>();
  return g;
}

}  // namespace

TwinConfig equivalence_defaults() {
  TwinConfig cfg;
  cfg.n = 32;
  cfg.d = 12;
  cfg.k = 4;
  cfg.m = 3;
  cfg.hidden = 16;
  cfg.steps = 1000;
  cfg.lr = 0.05;
  cfg.mode = nn::ProjectionMode::kFixed;
  return cfg;
}

Check equivalence(const TwinConfig& cfg) {
  // The same trainings in float64 (the claim) and float32 (the drift, reported).
  const TwinTrace tr = train_twins<double>(cfg);
  const TwinTrace tr32 = train_twins<float>(cfg);
  const double a_gap = max_of(tr.a_gap), theta_gap = max_of(tr.theta_gap);
  Check c;
  c.name = "equivalence";
  c.claim =
      "GD on (theta, W) through B moves A_t = B^T W_t and theta_t as GD on (theta, C) "
      "from C_0 = A_0: max over " +
      std::to_string(cfg.steps) + " steps of |A_t - C_t|, |theta_t - theta'_t| (float64)";
  c.value = std::max(a_gap, theta_gap);
  c.tolerance = kEquivalenceTolerance;
  c.ok = holds(c.value, c.tolerance, c.relation);
  c.figures = {{"max_A_gap", a_gap},
               {"max_theta_gap", theta_gap},
               {"float32_max_A_gap", max_of(tr32.a_gap)},
               {"float32_max_theta_gap", max_of(tr32.theta_gap)},
               {"B_orthonormality_error", tr.ortho_error.front()},
               {"initial_loss", tr.loss.front()},
               {"final_loss", tr.loss.back()},
               {"steps", double(cfg.steps)}};
  c.series = {{"step", steps_axis(tr.a_gap.size())},
              {"A_gap", tr.a_gap},
              {"theta_gap", tr.theta_gap},
              {"A_gap_float32", tr32.a_gap},
              {"loss", tr.loss}};
  return c;
}

Check chain_rule(const TwinConfig& cfg) {
  Twins<double> tw = make_twins<double>(cfg);
  Tape<double> tape;
  auto proj_loss = [&] { return regression_loss<double>(tw.projected, tw.phi, tw.y, tape, false); };
  auto dir_loss = [&] { return regression_loss<double>(tw.direct, tw.phi, tw.y, tape, false); };
  // dL/d[W; b] of the projected network and dL/d[C; c] of the direct one, from the tape.
  regression_loss<double>(tw.projected, tw.phi, tw.y, tape, true);
  regression_loss<double>(tw.direct, tw.phi, tw.y, tape, true);
  const Mat g_w = affine_grad(tw.projected.encoder), g_c = affine_grad(tw.direct.map);
  const Mat b = tw.projected.projection.basis.value.mat();
  // The proof's identity in row convention: dL/d[W; b] = (dL/d[A; a]) B^T.
  const double identity = (g_w - g_c * b.transpose()).cwiseAbs().maxCoeff();
  // Both gradients against central differences.
  nn::LinearT<double>& enc = tw.projected.encoder;
  nn::LinearT<double>& map = tw.direct.map;
  const Tensor64 dw = enc.weight.grad, db = enc.bias.grad, dc = map.weight.grad,
                 dcb = map.bias.grad;
  const FdResult fd_w = finite_difference(enc.weight.value, dw, proj_loss);
  const FdResult fd_b = finite_difference(enc.bias.value, db, proj_loss);
  const FdResult fd_c = finite_difference(map.weight.value, dc, dir_loss);
  const FdResult fd_cb = finite_difference(map.bias.value, dcb, dir_loss);
  const double fd_error =
      std::max({fd_w.max_error, fd_b.max_error, fd_c.max_error, fd_cb.max_error});
  const double min_grad = std::min(fd_w.max_abs_grad, fd_c.max_abs_grad);
  Check c;
  c.name = "chain_rule";
  c.claim =
      "the tape's dL/dW equals B dL/dA at A = B^T W (max abs difference); both match "
      "central differences to 1e-6 and are non-zero";
  c.value = identity;
  c.tolerance = kChainRuleTolerance;
  c.ok = holds(c.value, c.tolerance, c.relation) && fd_error <= kFdTolerance && min_grad > 0;
  c.figures = {{"chain_rule_error", identity},
               {"finite_difference_error", fd_error},
               {"finite_difference_tolerance", kFdTolerance},
               {"max_abs_dL_dW", fd_w.max_abs_grad},
               {"max_abs_dL_dC", fd_c.max_abs_grad}};
  return c;
}

}  // namespace orthorl::theory
