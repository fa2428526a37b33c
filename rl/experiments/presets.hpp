// Presets and agents, each in one table.
//
// A preset is a named flat config (every key of its agent, rl/core/config.hpp) that mirrors a
// table of the paper's appendix. An agent entry says how to turn a flat config into a typed,
// validated one and how to train it. `train`, `sweep` and `report` take the agent from the
// preset (or from the config file a run directory holds).
//
// A config is resolved in this order, later steps overriding earlier ones:
//   1. the preset, or --config FILE: a run's config.json ({"algorithm", "seed", "config"}) or a
//      flat object of overrides applied over the preset
//   2. the overrides (`--projection`, `--k`, ... as key=value, then every `--set key=value`)
//   3. the baseline rule: with projection none, k is the encoder width D unless set explicitly
//      (and then it must equal D)
//   4. the agent's parse and validation (InputError naming the key, the value, what is accepted)
#pragma once

#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "rl/core/run.hpp"

namespace orthorl::rl {

struct Preset {
  std::string name;       // "cartpole-dqn"
  std::string agent;      // "dqn"
  std::string source;     // where its values come from
  nlohmann::json config;  // flat: every key of the agent's config with its value
};

const std::vector<Preset>& presets();
const Preset& find_preset(const std::string& name);  // InputError listing the names
std::string preset_names();                           // "cartpole-dqn, acrobot-dqn"

struct AgentEntry {
  std::string name;
  // The flat config parsed into the agent's typed config, validated, and written back: the
  // canonical form config.json records.
  nlohmann::json (*canonical)(const nlohmann::json& flat);
  TrainResult (*train)(const nlohmann::json& flat, uint64_t seed, const TrainOptions& options);
  // Every key of its config: name, meaning, source of the default (one per config struct field).
  std::vector<KeyDoc> (*keys)();
  // Why a canonical config can never learn (one sentence each; empty if it can).
  std::vector<std::string> (*warnings)(const nlohmann::json& flat);
  // The agent of a run directory with this config and seed, read back from its checkpoint.
  SavedAgent (*restore)(const nlohmann::json& flat, uint64_t seed, const std::string& run_dir);
};
const AgentEntry& find_agent(const std::string& name);  // InputError listing the names

// An agent's table entry from its typed experiment config E (ExperimentConfig<Algo>, whose Algo
// lists its keys in for_each_key) and two functions: train(E, seed, options) and
// restore(E, seed, run_dir) as Run and restore_agent serve them (rl/core/run.hpp), beside
// validate(E) and, if the agent has one, learning_warnings(E), found by argument-dependent lookup.
template <typename E, TrainResult (*Train)(const E&, uint64_t, const TrainOptions&),
          SavedAgent (*Restore)(const E&, uint64_t, const std::string&)>
AgentEntry agent_entry(const char* name) {
  return {name,
          [](const nlohmann::json& flat) {
            const E c = E::from_json(flat);
            validate(c);
            return c.to_json();
          },
          [](const nlohmann::json& flat, uint64_t seed, const TrainOptions& options) {
            return Train(E::from_json(flat), seed, options);
          },
          E::key_docs,
          [](const nlohmann::json& flat) {
            if constexpr (requires(const E& e) { learning_warnings(e); })
              return learning_warnings(E::from_json(flat));
            else
              return std::vector<std::string>{};
          },
          [](const nlohmann::json& flat, uint64_t seed, const std::string& run_dir) {
            return Restore(E::from_json(flat), seed, run_dir);
          }};
}

// train and restore for an agent class A, built as A(c, seed) after validate(c), whose run
// records no schedule of its own (RunSpec::schedule empty), under the name A::kName.
template <typename E, typename A>
TrainResult train_agent(const E& c, uint64_t seed, const TrainOptions& options) {
  validate(c);
  A agent(c, seed);  // first: an env the agent refuses leaves the run directory alone
  Run run(RunSpec{A::kName, c.to_json(), seed, c.run, c.network, {}, E{}.to_json()}, options);
  return run.train(agent);
}
template <typename E, typename A>
SavedAgent restore_agent(const E& c, uint64_t seed, const std::string& run_dir) {
  validate(c);
  return restore_agent(RunSpec{A::kName, c.to_json(), seed, c.run, c.network, {}, E{}.to_json()},
                       std::make_unique<A>(c, seed), run_dir);
}
// The entry of such an agent class: agent_entry<Experiment, MyAgent>().
template <typename E, typename A>
AgentEntry agent_entry() {
  return agent_entry<E, train_agent<E, A>, restore_agent<E, A>>(A::kName);
}

// Adds an agent defined outside this library, with its presets, to the two tables, so that
// train, sweep and report (and a program's own copy of the command, cli/app.hpp) run it as
// they run DQN (examples/05_reinforce.cpp). Call it before anything reads the tables; a name
// that is already taken, or a preset naming another agent, is refused.
void register_agent(AgentEntry agent, const std::vector<Preset>& agent_presets);

struct ConfigRequest {
  std::string preset;                  // a preset name; may be empty with a run's config.json
  std::string config_file;             // --config FILE, or empty
  std::vector<std::string> overrides;  // key=value, in order
};

struct ResolvedConfig {
  std::string agent;
  nlohmann::json config;        // canonical flat config
  std::optional<uint64_t> seed; // the seed of a run's config.json
};

ResolvedConfig resolve_config(const ConfigRequest& request);

// The trained agent of a run directory: its config.json's agent, config and seed, and its
// checkpoint. InputError naming the directory when it is not a run's.
SavedAgent restore_run(const std::string& run_dir);

}  // namespace orthorl::rl
