#include "check_helpers.hpp"
#include "theory/trainable_basis.hpp"

using namespace orthorl;
using namespace orthorl::theory;
using orthorl::testing::check_holds;
using orthorl::testing::check_reports_failure;

TEST_CASE("a trainable B breaks the equivalence and leaves the orthonormal matrices") {
  const Check c = trainable_basis();
  check_holds(c);
  const auto& ortho = c.curve("orthonormality_error");
  CHECK(ortho.front() < 1e-12);  // it starts orthonormal
  CHECK(ortho.back() > 1e-3);    // and training moves it away
}

TEST_CASE("trainable_basis reports not-ok for a fixed B") {
  TwinConfig cfg = trainable_defaults();
  cfg.mode = nn::ProjectionMode::kFixed;
  cfg.steps = 100;
  check_reports_failure(trainable_basis(cfg));
}
