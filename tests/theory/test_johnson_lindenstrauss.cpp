#include "check_helpers.hpp"
#include "theory/johnson_lindenstrauss.hpp"

using namespace orthorl::theory;
using orthorl::testing::check_holds;
using orthorl::testing::check_reports_failure;

TEST_CASE("the lemma's bound grows with k and shrinks with the number of points") {
  CHECK(jl_lower_bound(128, 10, 0.5) > jl_lower_bound(64, 10, 0.5));
  CHECK(jl_lower_bound(128, 10, 0.5) > jl_lower_bound(128, 20, 0.5));
  CHECK(jl_lower_bound(8, 10, 0.5) < 0);  // vacuous at small k
  CHECK(jl_lower_bound(128, 10, 0.5) > 0.8);
  CHECK_THROWS_WITH_AS(jl_lower_bound(8, 10, 1.5), doctest::Contains("accepted: 0 < eps < 1"),
                       std::invalid_argument);
}

TEST_CASE("scaled random orthonormal projections keep distances as often as the lemma says") {
  const Check c = johnson_lindenstrauss();
  check_holds(c);
  const auto& worst = c.curve("worst_max_distortion");
  CHECK(worst.front() > worst.back());                                  // distortion falls with k
  CHECK(std::abs(c.figure("mean_squared_distance_ratio") - 1) < 0.02);  // unbiased on average
}

TEST_CASE("johnson_lindenstrauss reports not-ok for a projection without the sqrt(D/k) scale") {
  JlConfig cfg;
  cfg.scale = 0.7;
  cfg.trials = 20;
  check_reports_failure(johnson_lindenstrauss(cfg));
}
