#include "check_helpers.hpp"
#include "tensor/linalg.hpp"
#include "theory/equivalence.hpp"

using namespace orthorl;
using namespace orthorl::theory;
using orthorl::testing::check_holds;
using orthorl::testing::check_reports_failure;

namespace {
// The default sizes with fewer steps: enough to show a failure.
TwinConfig short_run() {
  TwinConfig cfg = equivalence_defaults();
  cfg.steps = 100;
  return cfg;
}
}  // namespace

TEST_CASE(
    "gradient descent through a fixed orthonormal B moves A_t and theta_t as the direct map") {
  const Check c = equivalence();
  check_holds(c);
  CHECK(c.figure("steps") == 1000);
  CHECK(c.figure("final_loss") < 0.5 * c.figure("initial_loss"));  // it did train
  CHECK(c.figure("float32_max_A_gap") > c.figure("max_A_gap"));    // reported, not asserted
  CHECK(c.curve("A_gap").size() == 1001);
}

TEST_CASE("equivalence reports not-ok for a fixed B that is not orthonormal") {
  TwinConfig cfg = short_run();
  Rng rng(cfg.seed, Rng::kStreamProjection);
  Tensor64 b = nn::orthonormal_basis(cfg.d, cfg.k, nn::ProjectionInit::kQr, rng);
  b.array() *= 1.1;  // B^T B = 1.21 I: fixed, but not orthonormal
  cfg.basis = b;
  cfg.mode = nn::ProjectionMode::kGaussian;  // the mode that accepts any fixed B
  check_reports_failure(equivalence(cfg));
}

TEST_CASE("equivalence reports not-ok for a trainable B") {
  TwinConfig cfg = short_run();
  cfg.mode = nn::ProjectionMode::kTrainable;
  check_reports_failure(equivalence(cfg));
}

TEST_CASE("equivalence reports not-ok when C_0 is not A_0") {
  TwinConfig cfg = short_run();
  cfg.c0_offset = 1e-6;
  check_reports_failure(equivalence(cfg));
}

TEST_CASE("the tape's dL/dW is B dL/dA, and both match central differences") {
  check_holds(chain_rule());
}

TEST_CASE("chain_rule reports not-ok when dL/dA is taken at another point than B^T W") {
  TwinConfig cfg = equivalence_defaults();
  cfg.c0_offset = 1e-3;
  check_reports_failure(chain_rule(cfg));
}
