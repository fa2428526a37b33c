#include "check_helpers.hpp"
#include "theory/rank_threshold.hpp"

using namespace orthorl::theory;
using orthorl::testing::check_holds;
using orthorl::testing::check_reports_failure;

TEST_CASE("the trained loss is ~0 exactly when k >= r and the Eckart-Young tail below") {
  const Check c = rank_threshold();
  check_holds(c);
  const auto& loss = c.curve("final_loss");
  REQUIRE(loss.size() == 6);       // k = 1..2r
  CHECK(loss[1] > loss[2] * 1e3);  // the drop at k = r = 3
}

TEST_CASE("rank_threshold reports not-ok for targets that are not linearly realizable") {
  RankThresholdConfig cfg;
  cfg.noise = 0.1;
  cfg.steps = 500;
  check_reports_failure(rank_threshold(cfg));
}
