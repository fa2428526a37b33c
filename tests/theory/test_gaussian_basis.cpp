#include "check_helpers.hpp"
#include "theory/gaussian_basis.hpp"

using namespace orthorl;
using namespace orthorl::theory;
using orthorl::testing::check_holds;
using orthorl::testing::check_reports_failure;

TEST_CASE("with a Gaussian B every step of A is preconditioned by B^T B") {
  check_holds(gaussian_preconditioner());
}

TEST_CASE("the one-step identity also holds for an orthonormal B, where B^T B = I") {
  TwinConfig cfg = gaussian_defaults();
  cfg.mode = nn::ProjectionMode::kFixed;
  check_holds(gaussian_preconditioner(cfg));
}

TEST_CASE("gaussian_preconditioner reports not-ok for a trainable B") {
  TwinConfig cfg = gaussian_defaults();
  cfg.mode = nn::ProjectionMode::kTrainable;
  cfg.steps = 50;
  check_reports_failure(gaussian_preconditioner(cfg));
}

TEST_CASE("with a Gaussian B, A_t leaves C_t and the norms outgrow the orthonormal run") {
  const Check c = gaussian_separation();
  check_holds(c);
  CHECK(c.figure("cond_BtB") > 1.5);
  CHECK(c.figure("eig_BtB_min") > 1.0);  // B^T B ~ D I: every direction is amplified
  CHECK(c.figure("h_norm_ratio_t0") > 1.0);
  CHECK(c.figure("A_norm_ratio_T") > 1.0);
}

TEST_CASE("gaussian_separation reports not-ok for an orthonormal B") {
  TwinConfig cfg = gaussian_defaults();
  cfg.mode = nn::ProjectionMode::kFixed;
  check_reports_failure(gaussian_separation(cfg));
}
