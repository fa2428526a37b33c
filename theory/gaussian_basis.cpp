#include "theory/gaussian_basis.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace orthorl::theory {

namespace {

constexpr double kOneStepTolerance = 1e-10;  // float64, per step
constexpr double kSeparation = 1e-2;         // max_t |A_t - C_t| that counts as separated
constexpr double kMinStep = 1e-6;            // A must move, or the identity holds vacuously
constexpr double kCondTwinTolerance = 1e-9;  // cond by eigenvalues against singular values
constexpr double kBlowUp = 100;              // peak ||h_t|| / ||h_0|| that counts as blown up

// Step sizes of the sweep in gaussian_separation.
constexpr double kSweepLr[] = {0.05, 0.1, 0.2, 0.3, 0.4, 0.45, 0.5, 0.6, 0.8, 1.0};

double max_of(const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); }

// The peak growth max_t ||h_t|| / ||h_0|| over the finite entries; a run blew up when that
// exceeds kBlowUp or an entry is not finite.
struct Growth {
  double peak = 0;
  bool blew_up = false;
};

Growth peak_growth(const std::vector<double>& h_norm) {
  Growth g;
  for (double v : h_norm) {
    if (std::isfinite(v))
      g.peak = std::max(g.peak, v / h_norm.front());
    else
      g.blew_up = true;
  }
  g.blew_up = g.blew_up || g.peak > kBlowUp;
  return g;
}

}  // namespace

TwinConfig gaussian_defaults() {
  TwinConfig cfg;
  cfg.n = 32;
  cfg.d = 12;
  cfg.k = 4;
  cfg.m = 3;
  cfg.hidden = 16;
  cfg.steps = 300;
  cfg.lr = 0.4;  // stable for both bases; the sweep in gaussian_separation goes beyond
  cfg.mode = nn::ProjectionMode::kGaussian;
  cfg.one_step = true;
  return cfg;
}

Check gaussian_preconditioner(const TwinConfig& cfg) {
  TwinConfig run = cfg;
  run.one_step = true;
  const TwinTrace tr = train_twins<double>(run);
  Check c;
  c.name = "gaussian_preconditioner";
  c.claim = "fixed B: every step gives A_{t+1} = A_t - eta (B^T B) dL/dA (max abs error over " +
            std::to_string(cfg.steps) + " steps, B " + nn::to_string(cfg.mode) + ", A moving)";
  c.value = max_of(tr.one_step);
  c.tolerance = kOneStepTolerance;
  c.ok = holds(c.value, c.tolerance, c.relation) && max_of(tr.a_step) > kMinStep;
  c.figures = {{"max_one_step_error", c.value},
               {"max_step_of_A", max_of(tr.a_step)},
               {"B_orthonormality_error", tr.ortho_error.front()}};
  c.series = {{"one_step_error", tr.one_step}};
  return c;
}

Check gaussian_separation(const TwinConfig& cfg) {
  // The configured B and, at the same step size and seed, a fixed orthonormal one.
  TwinConfig ortho = cfg;
  ortho.mode = nn::ProjectionMode::kFixed;
  ortho.basis.reset();
  const TwinTrace g = train_twins<double>(cfg);
  const TwinTrace o = train_twins<double>(ortho);
  // cond(B^T B) by its eigenvalues, and by the singular values of B squared (the twin).
  const Mat b = g.basis.mat();
  const auto eig = linalg::sym_eig<double>(b.transpose() * b);
  const double cond_eig = eig.w(eig.w.size() - 1) / eig.w(0);
  const Vec sv = linalg::singular_values<double>(b);
  const double cond_svd = (sv(0) * sv(0)) / (sv(sv.size() - 1) * sv(sv.size() - 1));
  const double cond_gap = std::abs(cond_eig - cond_svd) / cond_svd;
  // A step-size sweep: the peak feature-norm growth of both bases, and which runs blew up.
  std::vector<double> sweep_lr, peak_g, peak_o, blown_g, blown_o;
  double first_blown_g = std::numeric_limits<double>::quiet_NaN(), first_blown_o = first_blown_g;
  for (double lr : kSweepLr) {
    TwinConfig sg = cfg, so = ortho;
    sg.lr = so.lr = lr;
    sg.one_step = so.one_step = false;
    const Growth grow_g = peak_growth(train_twins<double>(sg).h_norm);
    const Growth grow_o = peak_growth(train_twins<double>(so).h_norm);
    sweep_lr.push_back(lr);
    peak_g.push_back(grow_g.peak);
    peak_o.push_back(grow_o.peak);
    blown_g.push_back(grow_g.blew_up);
    blown_o.push_back(grow_o.blew_up);
    if (grow_g.blew_up && std::isnan(first_blown_g)) first_blown_g = lr;
    if (grow_o.blew_up && std::isnan(first_blown_o)) first_blown_o = lr;
  }
  Check c;
  c.name = "gaussian_separation";
  c.claim = "fixed B " + nn::to_string(cfg.mode) +
            ": A_t = B^T W_t and the direct C_t (C_0 = "
            "A_0) separate, max_t |A_t - C_t| over " +
            std::to_string(cfg.steps) + " steps";
  c.value = max_of(g.a_gap);
  c.tolerance = kSeparation;
  c.relation = Relation::kAtLeast;
  c.ok = holds(c.value, c.tolerance, c.relation) && cond_gap <= kCondTwinTolerance;
  c.figures = {{"cond_BtB", cond_eig},
               {"cond_BtB_from_singular_values", cond_svd},
               {"eig_BtB_min", eig.w(0)},
               {"eig_BtB_max", eig.w(eig.w.size() - 1)},
               {"lr", cfg.lr},
               {"A_norm_ratio_t0", g.a_norm.front() / o.a_norm.front()},
               {"A_norm_ratio_T", g.a_norm.back() / o.a_norm.back()},
               {"h_norm_ratio_t0", g.h_norm.front() / o.h_norm.front()},
               {"h_norm_ratio_T", g.h_norm.back() / o.h_norm.back()},
               {"A_growth_gaussian", g.a_norm.back() / g.a_norm.front()},
               {"A_growth_orthonormal", o.a_norm.back() / o.a_norm.front()},
               {"h_growth_gaussian", g.h_norm.back() / g.h_norm.front()},
               {"h_growth_orthonormal", o.h_norm.back() / o.h_norm.front()},
               {"final_loss_gaussian", g.loss.back()},
               {"final_loss_orthonormal", o.loss.back()},
               {"first_blow_up_lr_gaussian", first_blown_g},
               {"first_blow_up_lr_orthonormal", first_blown_o}};
  std::vector<double> steps(g.a_norm.size());
  std::iota(steps.begin(), steps.end(), 0.0);
  c.series = {{"step", steps},
              {"A_norm_gaussian", g.a_norm},
              {"A_norm_orthonormal", o.a_norm},
              {"h_norm_gaussian", g.h_norm},
              {"h_norm_orthonormal", o.h_norm},
              {"A_gap_gaussian", g.a_gap},
              {"A_gap_orthonormal", o.a_gap},
              {"loss_gaussian", g.loss},
              {"loss_orthonormal", o.loss},
              {"sweep_lr", sweep_lr},
              {"sweep_peak_h_growth_gaussian", peak_g},
              {"sweep_peak_h_growth_orthonormal", peak_o},
              {"sweep_blew_up_gaussian", blown_g},
              {"sweep_blew_up_orthonormal", blown_o}};
  return c;
}

}  // namespace orthorl::theory
