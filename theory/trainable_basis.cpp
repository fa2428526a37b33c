#include "theory/trainable_basis.hpp"

#include <algorithm>
#include <numeric>

#include "theory/equivalence.hpp"
#include "theory/finite_difference.hpp"

namespace orthorl::theory {

namespace {

constexpr double kSeparation = 1e-2;   // max_t |A_t - C_t| that counts as separated
constexpr double kFdTolerance = 1e-6;  // central differences, h = 1e-6

double max_of(const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); }

}  // namespace

TwinConfig trainable_defaults() {
  TwinConfig cfg = equivalence_defaults();
  cfg.mode = nn::ProjectionMode::kTrainable;
  return cfg;
}

Check trainable_basis(const TwinConfig& cfg) {
  const TwinTrace tr = train_twins<double>(cfg);
  // dL/dB at step 0 from the tape, against central differences.
  Twins<double> tw = make_twins<double>(cfg);
  Tape<double> tape;
  regression_loss<double>(tw.projected, tw.phi, tw.y, tape, true);
  nn::ParamT<double>& basis = tw.projected.projection.basis;
  const Tensor64 db = basis.grad;
  const FdResult fd = finite_difference(basis.value, db, [&] {
    return regression_loss<double>(tw.projected, tw.phi, tw.y, tape, false);
  });
  Check c;
  c.name = "trainable_basis";
  c.claim =
      "trainable B: A_t = B_t^T W_t and the direct C_t (C_0 = A_0) separate, max_t "
      "|A_t - C_t| over " +
      std::to_string(cfg.steps) +
      " steps; dL/dB non-zero and "
      "matching central differences to 1e-6";
  c.value = max_of(tr.a_gap);
  c.tolerance = kSeparation;
  c.relation = Relation::kAtLeast;
  c.ok = holds(c.value, c.tolerance, c.relation) && fd.max_error <= kFdTolerance &&
         fd.max_abs_grad > 0;
  c.figures = {{"max_A_gap", c.value},
               {"max_orthonormality_error", max_of(tr.ortho_error)},
               {"final_orthonormality_error", tr.ortho_error.back()},
               {"dL_dB_finite_difference_error", fd.max_error},
               {"max_abs_dL_dB", fd.max_abs_grad},
               {"final_loss", tr.loss.back()}};
  std::vector<double> steps(tr.a_gap.size());
  std::iota(steps.begin(), steps.end(), 0.0);
  c.series = {{"step", steps}, {"orthonormality_error", tr.ortho_error}, {"A_gap", tr.a_gap}};
  return c;
}

}  // namespace orthorl::theory
