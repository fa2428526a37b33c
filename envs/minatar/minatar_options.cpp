#include "envs/minatar/minatar_options.hpp"

#include <string_view>

namespace orthorl::envs {

namespace {

constexpr std::string_view kKeys[] = {"sticky_action_prob", "actions", "difficulty_ramping",
                                      "max_episode_steps"};

bool parse_switch(const std::string& key, const std::string& value) {
  if (value == "on" || value == "true" || value == "1") return true;
  if (value == "off" || value == "false" || value == "0") return false;
  bad_option(key, value, "on or off (true/false, 1/0)");
}

}  // namespace

MinAtarOptions minatar_options(const std::string& id, const EnvOptions& options) {
  options.check_keys(id, kKeys);
  MinAtarOptions m;
  // Each option that is set, parsed and range-checked.
  if (const std::string* v = options.find("sticky_action_prob")) {
    const char* accepted = "a probability in [0, 1]";
    m.sticky_action_prob = option_number("sticky_action_prob", *v, accepted);
    if (!(m.sticky_action_prob >= 0 && m.sticky_action_prob <= 1))
      bad_option("sticky_action_prob", *v, accepted);
  }
  if (const std::string* v = options.find("actions")) {
    if (*v != "minimal" && *v != "full") bad_option("actions", *v, "minimal or full");
    m.minimal_action_set = *v == "minimal";
  }
  if (const std::string* v = options.find("difficulty_ramping"))
    m.difficulty_ramping = parse_switch("difficulty_ramping", *v);
  if (const std::string* v = options.find("max_episode_steps"))
    m.max_episode_steps =
        option_count("max_episode_steps", *v, 0, "a whole number of steps >= 0 (0 = no cap)");
  return m;
}

}  // namespace orthorl::envs
