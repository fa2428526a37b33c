#include <set>

#include "check_helpers.hpp"
#include "theory/registry.hpp"

using namespace orthorl::theory;

TEST_CASE("the registry lists every check once, in the issue's order") {
  std::set<std::string> names;
  for (const CheckEntry& e : registry()) names.insert(e.name);
  CHECK(names.size() == registry().size());
  CHECK(registry().size() == 11);
  CHECK(registry().front().name == "sufficiency");
  CHECK(registry().back().name == "init_uniform");
}

TEST_CASE("run finds a check by name and refuses an unknown one, listing the known ones") {
  const Check c = run("init_orthonormal");
  CHECK(c.name == "init_orthonormal");
  CHECK(c.ok);
  CHECK_THROWS_WITH_AS(run("orthogonality"),
                       doctest::Contains("unknown theory check 'orthogonality'; accepted: "
                                         "sufficiency, eckart_young, equivalence"),
                       std::invalid_argument);
}
