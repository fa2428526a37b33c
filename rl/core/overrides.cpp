#include "rl/core/overrides.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

#include "tensor/error.hpp"

namespace orthorl::rl {

namespace {

// Parses the whole string as an integer or a number; false if anything is left over.
bool parse_int(const std::string& s, int64_t& out) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(s.c_str(), &end, 10);
  if (errno != 0 || *end != '\0') {
    // Accept integral scientific forms such as 5e5.
    const double d = std::strtod(s.c_str(), &end);
    if (*end != '\0' || !std::isfinite(d) || d != std::floor(d) || std::abs(d) > 9e15) return false;
    out = int64_t(d);
    return true;
  }
  out = v;
  return true;
}

bool parse_double(const std::string& s, double& out) {
  if (s.empty()) return false;
  char* end = nullptr;
  out = std::strtod(s.c_str(), &end);
  return *end == '\0' && std::isfinite(out);
}

}  // namespace

std::string key_list(const nlohmann::json& config) {
  std::string s;
  for (auto it = config.begin(); it != config.end(); ++it) s += (s.empty() ? "" : ", ") + it.key();
  return s;
}

void apply_override(nlohmann::json& config, const std::string& key_value) {
  const size_t eq = key_value.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError("override '" + key_value + "' is not of the form key=value");
  const std::string key = key_value.substr(0, eq), value = key_value.substr(eq + 1);
  if (!config.contains(key))
    throw InputError("unknown config key '" + key + "'; accepted: " + key_list(config));
  nlohmann::json& slot = config[key];
  if (slot.is_boolean()) {
    if (value != "true" && value != "false")
      throw InputError("config key '" + key + "' takes true or false, got '" + value +
                                  "'");
    slot = value == "true";
  } else if (slot.is_number_integer()) {
    int64_t v;
    if (!parse_int(value, v))
      throw InputError("config key '" + key + "' takes an integer, got '" + value +
                                  "'");
    slot = v;
  } else if (slot.is_number()) {
    double v;
    if (!parse_double(value, v))
      throw InputError("config key '" + key + "' takes a finite number, got '" +
                                  value + "'");
    slot = v;
  } else {
    slot = value;
  }
}

}  // namespace orthorl::rl
