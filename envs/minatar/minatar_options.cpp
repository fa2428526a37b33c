#include "envs/minatar/minatar_options.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <string_view>

#include "tensor/error.hpp"

namespace orthorl::envs {

namespace {

constexpr std::string_view kKeys[] = {"sticky_action_prob", "actions", "difficulty_ramping",
                                      "max_episode_steps"};

[[noreturn]] void bad_value(const std::string& key, const std::string& value,
                            const char* accepted) {
  throw InputError("env option " + key + "=" + value + ": expected " + accepted);
}

double parse_double(const std::string& key, const std::string& value, const char* accepted) {
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(value.c_str(), &end);
  if (value.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(v))
    bad_value(key, value, accepted);
  return v;
}

bool parse_switch(const std::string& key, const std::string& value) {
  if (value == "on" || value == "true" || value == "1") return true;
  if (value == "off" || value == "false" || value == "0") return false;
  bad_value(key, value, "on or off (true/false, 1/0)");
}

}  // namespace

MinAtarOptions minatar_options(const std::string& id, const EnvOptions& options) {
  options.check_keys(id, kKeys);
  MinAtarOptions m;
  // Each option that is set, parsed and range-checked.
  if (const std::string* v = options.find("sticky_action_prob")) {
    const char* accepted = "a probability in [0, 1]";
    m.sticky_action_prob = parse_double("sticky_action_prob", *v, accepted);
    if (!(m.sticky_action_prob >= 0 && m.sticky_action_prob <= 1))
      bad_value("sticky_action_prob", *v, accepted);
  }
  if (const std::string* v = options.find("actions")) {
    if (*v != "minimal" && *v != "full") bad_value("actions", *v, "minimal or full");
    m.minimal_action_set = *v == "minimal";
  }
  if (const std::string* v = options.find("difficulty_ramping"))
    m.difficulty_ramping = parse_switch("difficulty_ramping", *v);
  if (const std::string* v = options.find("max_episode_steps")) {
    const char* accepted = "a whole number of steps >= 0 (0 = no cap)";
    const double n = parse_double("max_episode_steps", *v, accepted);
    if (!(n >= 0 && n <= 2e9 && n == std::floor(n))) bad_value("max_episode_steps", *v, accepted);
    m.max_episode_steps = int(n);
  }
  return m;
}

}  // namespace orthorl::envs
