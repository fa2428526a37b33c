// The registry of theory checks: every check by name, in the order of issue 3's list, each with
// its default configuration (fixed seeds, sizes that run in seconds).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "theory/check.hpp"

namespace orthorl::theory {

struct CheckEntry {
  std::string name;
  std::string part;  // which part of the proposition it speaks to
  std::function<Check()> run;
};

// All checks, in order.
const std::vector<CheckEntry>& registry();

// "sufficiency, eckart_young, ...", for messages.
std::string known_checks();

// Runs every check in order.
std::vector<Check> run_all();

// Runs one check; an unknown name throws std::invalid_argument listing the known ones.
Check run(const std::string& name);

}  // namespace orthorl::theory
