// Shared helpers of the theory tests: one way to assert that a check holds, and one way to
// assert that it reports not-ok (so that no check passes vacuously).
#pragma once

#include <doctest/doctest.h>

#include <cmath>
#include <string>

#include "theory/check.hpp"

namespace orthorl::testing {

// Everything a failing assertion should show about a check.
inline std::string describe(const theory::Check& c) {
  std::string s = c.name + ": " + c.claim + "\n  value " + std::to_string(c.value) + " " +
                  theory::to_string(c.relation) + " " + std::to_string(c.tolerance);
  for (const auto& [k, v] : c.figures) s += "\n  " + k + " = " + theory::format_number(v);
  return s;
}

inline void check_holds(const theory::Check& c) {
  INFO(describe(c));
  CHECK(c.ok);
  CHECK(theory::holds(c.value, c.tolerance, c.relation));
}

inline void check_reports_failure(const theory::Check& c) {
  INFO(describe(c));
  CHECK_FALSE(c.ok);
}

}  // namespace orthorl::testing
