#include "check_helpers.hpp"
#include "theory/sufficiency.hpp"

using namespace orthorl;
using namespace orthorl::theory;
using orthorl::testing::check_holds;
using orthorl::testing::check_reports_failure;

TEST_CASE("the paper's construction realises Theta* phi exactly for every k >= r") {
  const Check c = sufficiency();
  check_holds(c);
  CHECK(c.curve("k").front() == 3);
  CHECK(c.curve("k").back() == 10);
  CHECK(c.figure("max_abs_target") > 0.1);  // the targets are not trivially zero
}

TEST_CASE("sufficiency reports not-ok for a width below the rank") {
  SufficiencyConfig cfg;
  cfg.k_min = cfg.r - 1;
  check_reports_failure(sufficiency(cfg));
}

TEST_CASE("sufficiency reports not-ok for a Gaussian B, for which B^T W* is not A*") {
  SufficiencyConfig cfg;
  cfg.mode = nn::ProjectionMode::kGaussian;
  check_reports_failure(sufficiency(cfg));
}

TEST_CASE("below the rank, least squares stops exactly at the positive Eckart-Young tail") {
  const Check c = eckart_young();
  check_holds(c);
  const auto& tail = c.curve("eckart_young_tail");
  REQUIRE(tail.size() == 2);  // k = 1, 2 below r = 3
  CHECK(tail[0] > tail[1]);
  CHECK(tail[1] > 0.1);
}

TEST_CASE("eckart_young reports not-ok when the features are not whitened") {
  // The tail of Theta*'s singular values is the sample optimum only when Phi^T Phi / N = I.
  SufficiencyConfig cfg;
  cfg.whiten = false;
  check_reports_failure(eckart_young(cfg));
}

TEST_CASE("bad widths are refused with what is accepted") {
  SufficiencyConfig cfg;
  cfg.k_max = cfg.d + 1;
  CHECK_THROWS_WITH_AS(sufficiency(cfg), doctest::Contains("accepted: 1 <= k_min <= k_max <= D"),
                       std::invalid_argument);
}
