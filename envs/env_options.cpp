#include "envs/env_options.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "tensor/error.hpp"

namespace orthorl::envs {

void EnvOptions::set(const std::string& key, const std::string& value) {
  for (auto& [k, v] : entries)
    if (k == key) {
      v = value;
      return;
    }
  entries.emplace_back(key, value);
}

EnvOptions EnvOptions::parse(std::span<const std::string> key_values) {
  EnvOptions o;
  for (const std::string& kv : key_values) {
    const size_t eq = kv.find('=');
    if (eq == std::string::npos || eq == 0)
      throw InputError("env option '" + kv + "' is not key=value (such as actions=full)");
    o.set(kv.substr(0, eq), kv.substr(eq + 1));
  }
  return o;
}

const std::string* EnvOptions::find(std::string_view key) const {
  for (const auto& [k, v] : entries)
    if (k == key) return &v;
  return nullptr;
}

void EnvOptions::check_keys(const std::string& env_id,
                            std::span<const std::string_view> accepted) const {
  for (const auto& [key, value] : entries) {
    if (std::find(accepted.begin(), accepted.end(), key) != accepted.end()) continue;
    if (accepted.empty())
      throw InputError("unknown env option '" + key + "' for " + env_id + ", which takes none");
    std::string keys;
    for (std::string_view k : accepted) keys += (keys.empty() ? "" : ", ") + std::string(k);
    throw InputError("unknown env option '" + key + "' for " + env_id + "; accepted: " + keys);
  }
}

void bad_option(const std::string& key, const std::string& value, const char* accepted) {
  throw InputError("env option " + key + "=" + value + ": expected " + accepted);
}

double option_number(const std::string& key, const std::string& value, const char* accepted) {
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(value.c_str(), &end);
  if (value.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(v))
    bad_option(key, value, accepted);
  return v;
}

int option_count(const std::string& key, const std::string& value, int low, const char* accepted) {
  const double n = option_number(key, value, accepted);
  if (!(n >= low && n <= 2e9 && n == std::floor(n))) bad_option(key, value, accepted);
  return int(n);
}

}  // namespace orthorl::envs
