#include <limits>

#include "check_helpers.hpp"

using namespace orthorl::theory;

TEST_CASE("holds compares by the relation and never accepts NaN") {
  CHECK(holds(1e-12, 1e-10, Relation::kAtMost));
  CHECK_FALSE(holds(1e-9, 1e-10, Relation::kAtMost));
  CHECK(holds(0.5, 1e-2, Relation::kAtLeast));
  CHECK_FALSE(holds(1e-3, 1e-2, Relation::kAtLeast));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK_FALSE(holds(nan, 1.0, Relation::kAtMost));
  CHECK_FALSE(holds(nan, 1.0, Relation::kAtLeast));
}

TEST_CASE("a check's figures and series are found by name, and a missing one is named") {
  Check c;
  c.name = "demo";
  c.figures = {{"drift", 0.25}};
  c.series = {{"step", {0, 1, 2}}};
  CHECK(c.figure("drift") == 0.25);
  CHECK(c.curve("step").size() == 3);
  CHECK_THROWS_WITH_AS(c.figure("cond"), doctest::Contains("no figure 'cond'; it has: drift"),
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(c.curve("loss"), doctest::Contains("it has: step"), std::invalid_argument);
}
