// EnvOptions: the key=value options an env is made with, as people pass them on the command line
// (`-o actions=full`) and in configs. Generic here: keys are kept in the order they first appear,
// a later value of a key overrides an earlier one, and each env family checks the keys it is
// given and parses their values itself when the env is made (registry.hpp lists them).
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace orthorl::envs {

struct EnvOptions {
  std::vector<std::pair<std::string, std::string>> entries;  // (key, value), each key once

  // Set one option; a key given before gets the new value in its place.
  void set(const std::string& key, const std::string& value);
  // Options from "key=value" strings, later ones overriding earlier ones; a string without '='
  // or with an empty key throws InputError.
  static EnvOptions parse(std::span<const std::string> key_values);

  bool empty() const { return entries.empty(); }
  // The value of key, or nullptr when it is not set.
  const std::string* find(std::string_view key) const;
  // Throws InputError naming the first key outside `accepted`, the env and the keys it accepts.
  void check_keys(const std::string& env_id, std::span<const std::string_view> accepted) const;
};

// The value parsers the families share. Each throws InputError "env option key=value: expected
// <accepted>" on a bad value.
[[noreturn]] void bad_option(const std::string& key, const std::string& value,
                             const char* accepted);
// A finite number, the whole value read.
double option_number(const std::string& key, const std::string& value, const char* accepted);
// A whole number in [low, 2e9].
int option_count(const std::string& key, const std::string& value, int low, const char* accepted);

}  // namespace orthorl::envs
