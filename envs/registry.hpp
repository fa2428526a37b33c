// The registry: every environment by its id, with the options people pass on the command line
// and in configs.
//
//   make("CartPole-v1"), make("Breakout-MinAtar", EnvOptions::parse({"actions=full"}))
//
// Options are key=value strings (the CLI and configs share them):
//   sticky_action_prob=P     MinAtar: probability of repeating the previous action, default 0.1
//   actions=minimal|full     MinAtar: the game's minimal action set (default) or all six
//   difficulty_ramping=on|off  MinAtar: speed-up over time in the games that ramp, default on
//   max_episode_steps=N      MinAtar: truncate episodes after N steps, default 0 (no cap)
// Classic control takes no options (its 500-step limit is part of the env): passing one is an
// error naming it.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "envs/env.hpp"
#include "envs/minatar/minatar_env.hpp"

namespace orthorl::envs {

struct EnvOptions {
  // Unset means the default; the classic control envs refuse any option that is set.
  std::optional<double> sticky_action_prob;  // default 0.1
  std::optional<bool> minimal_action_set;    // default true (minimal)
  std::optional<bool> difficulty_ramping;    // default true (on)
  std::optional<int> max_episode_steps;      // default 0 (no cap)

  // Set one option from its text form; an unknown key or a bad value throws invalid_argument.
  void set(const std::string& key, const std::string& value);
  // Options from "key=value" strings, later ones overriding earlier ones.
  static EnvOptions parse(std::span<const std::string> key_values);
  // The MinAtar options with defaults filled in.
  MinAtarOptions minatar() const;
  // The keys of the options that are set.
  std::vector<std::string> given() const;
};

// A new env by id; an unknown id throws invalid_argument listing the known ones.
EnvPtr make(const std::string& id, const EnvOptions& options = {});

// The registered ids in table order.
std::vector<std::string> registered_ids();

}  // namespace orthorl::envs
