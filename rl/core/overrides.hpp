// `key=value` overrides of a flat config (rl/core/config.hpp), checked against its keys and the
// types of their values.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace orthorl::rl {

// Applies "key=value" to a flat JSON object of defaults: the key must exist, and the value must
// parse as the existing value's type (integer, number, boolean true/false, or string). Throws
// InputError naming the key or value and what is accepted.
void apply_override(nlohmann::json& config, const std::string& key_value);

// The keys of a flat JSON object, comma-separated, for error messages and --help.
std::string key_list(const nlohmann::json& config);

}  // namespace orthorl::rl
