// Check: one numerical claim of the paper's proposition (Section 3, Appendix "Expressivity
// Analysis"), as numbers that a test asserts and a runner prints.
//
// A check measures `value` and compares it with `tolerance` by `relation`: value <= tolerance
// for an error that must vanish, value >= tolerance for an effect that must appear. `ok` is
// that comparison and every twin condition the claim names (a brute-force or finite-difference
// counterpart of the analytic quantity). `figures` are the other numbers it measured (twins,
// reported drifts); `series` are measured curves, for plots.
#pragma once

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace orthorl::theory {

enum class Relation { kAtMost, kAtLeast };

using Figures = std::vector<std::pair<std::string, double>>;
using Series = std::vector<std::pair<std::string, std::vector<double>>>;

struct Check {
  std::string name;   // registry name, e.g. "equivalence"
  std::string claim;  // the claim in words, with every condition ok stands for
  double value = 0;
  double tolerance = 0;
  bool ok = false;
  Relation relation = Relation::kAtMost;
  Figures figures;
  Series series;

  // The named figure or series; throws std::invalid_argument naming the ones it has.
  double figure(const std::string& key) const;
  const std::vector<double>& curve(const std::string& key) const;
};

// value <= tolerance (kAtMost) or value >= tolerance (kAtLeast); NaN never holds.
inline bool holds(double value, double tolerance, Relation r) {
  return r == Relation::kAtMost ? value <= tolerance : value >= tolerance;
}

// A number in %g style ("0.5", "1e-09"), for claims and prints.
std::string format_number(double v);

// "<=" or ">=".
inline const char* to_string(Relation r) { return r == Relation::kAtMost ? "<=" : ">="; }

}  // namespace orthorl::theory
