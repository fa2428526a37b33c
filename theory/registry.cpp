#include "theory/registry.hpp"

#include <stdexcept>

#include "tensor/error.hpp"

#include "theory/equivalence.hpp"
#include "theory/gaussian_basis.hpp"
#include "theory/initializers.hpp"
#include "theory/johnson_lindenstrauss.hpp"
#include "theory/rank_threshold.hpp"
#include "theory/sufficiency.hpp"
#include "theory/trainable_basis.hpp"

namespace orthorl::theory {

const std::vector<CheckEntry>& registry() {
  static const std::vector<CheckEntry> entries = {
      {"sufficiency", "1: representational sufficiency", [] { return sufficiency(); }},
      {"eckart_young", "1: representational sufficiency", [] { return eckart_young(); }},
      {"equivalence", "2: trainability", [] { return equivalence(); }},
      {"chain_rule", "2: trainability", [] { return chain_rule(); }},
      {"gaussian_preconditioner", "2: trainability, B not orthonormal",
       [] { return gaussian_preconditioner(); }},
      {"gaussian_separation", "2: trainability, B not orthonormal",
       [] { return gaussian_separation(); }},
      {"trainable_basis", "2: trainability, B trained", [] { return trainable_basis(); }},
      {"johnson_lindenstrauss", "random orthonormal B as an isometry",
       [] { return johnson_lindenstrauss(); }},
      {"rank_threshold", "1 and 2: the recovery threshold in k", [] { return rank_threshold(); }},
      {"init_orthonormal", "the B the proposition assumes", [] { return init_orthonormal(); }},
      {"init_uniform", "the B the proposition assumes", [] { return init_uniform(); }},
  };
  return entries;
}

std::string known_checks() {
  std::string out;
  for (const CheckEntry& e : registry()) out += (out.empty() ? "" : ", ") + e.name;
  return out;
}

std::vector<Check> run_all() {
  std::vector<Check> out;
  for (const CheckEntry& e : registry()) out.push_back(e.run());
  return out;
}

Check run(const std::string& name) {
  for (const CheckEntry& e : registry())
    if (e.name == name) return e.run();
  throw InputError("unknown theory check '" + name + "'; accepted: " + known_checks());
}

}  // namespace orthorl::theory
