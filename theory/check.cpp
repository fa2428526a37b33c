#include "theory/check.hpp"

#include <cstdio>

namespace orthorl::theory {

namespace {

// The keys of a list of named entries, comma-separated, for error messages.
template <typename List>
std::string keys_of(const List& list) {
  std::string out;
  for (const auto& [key, unused] : list) out += (out.empty() ? "" : ", ") + key;
  return out.empty() ? "none" : out;
}

}  // namespace

std::string format_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

double Check::figure(const std::string& key) const {
  for (const auto& [k, v] : figures)
    if (k == key) return v;
  throw std::invalid_argument("check " + name + ": no figure '" + key +
                              "'; it has: " + keys_of(figures));
}

const std::vector<double>& Check::curve(const std::string& key) const {
  for (const auto& [k, v] : series)
    if (k == key) return v;
  throw std::invalid_argument("check " + name + ": no series '" + key +
                              "'; it has: " + keys_of(series));
}

}  // namespace orthorl::theory
