#include "envs/registry.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

#include "envs/classic/acrobot.hpp"
#include "envs/classic/cartpole.hpp"
#include "envs/minatar/games.hpp"

namespace orthorl::envs {

namespace {
enum class Family { kClassicControl, kMinAtar };

struct Registration {
  const char* id;
  Family family;
  EnvPtr (*make)(const MinAtarOptions&);
};

template <class E>
EnvPtr classic(const MinAtarOptions&) {
  return std::make_unique<E>();
}

// The registered environments, one line each.
constexpr Registration kRegistry[] = {
    {"CartPole-v1", Family::kClassicControl, classic<CartPole>},
    {"Acrobot-v1", Family::kClassicControl, classic<Acrobot>},
    {"Breakout-MinAtar", Family::kMinAtar, make_breakout},
    {"SpaceInvaders-MinAtar", Family::kMinAtar, make_space_invaders},
    {"Freeway-MinAtar", Family::kMinAtar, make_freeway},
    {"Asterix-MinAtar", Family::kMinAtar, make_asterix},
    {"Seaquest-MinAtar", Family::kMinAtar, make_seaquest},
};

constexpr const char* kOptionKeys =
    "sticky_action_prob, actions, difficulty_ramping, max_episode_steps";

std::string known_ids() {
  std::string s;
  for (const Registration& r : kRegistry) s += (s.empty() ? "" : ", ") + std::string(r.id);
  return s;
}

[[noreturn]] void bad_value(const std::string& key, const std::string& value,
                            const char* accepted) {
  throw std::invalid_argument("env option " + key + "=" + value + ": expected " + accepted);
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

void EnvOptions::set(const std::string& key, const std::string& value) {
  if (key == "sticky_action_prob") {
    const char* accepted = "a probability in [0, 1]";
    const double p = parse_double(key, value, accepted);
    if (!(p >= 0 && p <= 1)) bad_value(key, value, accepted);
    sticky_action_prob = p;
  } else if (key == "actions") {
    if (value != "minimal" && value != "full") bad_value(key, value, "minimal or full");
    minimal_action_set = value == "minimal";
  } else if (key == "difficulty_ramping") {
    difficulty_ramping = parse_switch(key, value);
  } else if (key == "max_episode_steps") {
    const char* accepted = "a whole number of steps >= 0 (0 = no cap)";
    const double n = parse_double(key, value, accepted);
    if (!(n >= 0 && n <= 2e9 && n == std::floor(n))) bad_value(key, value, accepted);
    max_episode_steps = int(n);
  } else {
    throw std::invalid_argument("unknown env option '" + key + "'; accepted: " + kOptionKeys);
  }
}

EnvOptions EnvOptions::parse(std::span<const std::string> key_values) {
  EnvOptions o;
  for (const std::string& kv : key_values) {
    const size_t eq = kv.find('=');
    if (eq == std::string::npos || eq == 0)
      throw std::invalid_argument("env option '" + kv +
                                  "' is not key=value; accepted keys: " + kOptionKeys);
    o.set(kv.substr(0, eq), kv.substr(eq + 1));
  }
  return o;
}

MinAtarOptions EnvOptions::minatar() const {
  MinAtarOptions m;
  if (sticky_action_prob) m.sticky_action_prob = *sticky_action_prob;
  if (minimal_action_set) m.minimal_action_set = *minimal_action_set;
  if (difficulty_ramping) m.difficulty_ramping = *difficulty_ramping;
  if (max_episode_steps) m.max_episode_steps = *max_episode_steps;
  return m;
}

std::vector<std::string> EnvOptions::given() const {
  std::vector<std::string> keys;
  if (sticky_action_prob) keys.push_back("sticky_action_prob");
  if (minimal_action_set) keys.push_back("actions");
  if (difficulty_ramping) keys.push_back("difficulty_ramping");
  if (max_episode_steps) keys.push_back("max_episode_steps");
  return keys;
}

EnvPtr make(const std::string& id, const EnvOptions& options) {
  for (const Registration& r : kRegistry) {
    if (id != r.id) continue;
    // Classic control has no options: name the first one given.
    const std::vector<std::string> given = options.given();
    if (r.family == Family::kClassicControl && !given.empty())
      throw std::invalid_argument("env option " + given[0] +
                                  " applies to the MinAtar games only, not to " + id);
    return r.make(options.minatar());
  }
  throw std::invalid_argument("unknown env '" + id + "'; known: " + known_ids());
}

std::vector<std::string> registered_ids() {
  std::vector<std::string> ids;
  for (const Registration& r : kRegistry) ids.push_back(r.id);
  return ids;
}

}  // namespace orthorl::envs
