#include "rl/experiments/presets.hpp"

#include <filesystem>
#include <stdexcept>

#include "rl/agents/dqn.hpp"
#include "rl/agents/ppo.hpp"
#include "rl/agents/pqn.hpp"
#include "rl/core/overrides.hpp"
#include "tensor/atomic_file.hpp"

namespace orthorl::rl {

namespace {

nlohmann::json dqn_preset(const std::string& env) {
  DqnExperiment c;  // the defaults are the paper's table
  c.run.env = env;
  return c.to_json();
}

Preset ppo_preset(const char* name, const std::string& env) {
  return {name, "ppo",
          "the paper's Appendix A, Table \"MinAtar PPO hyperparameters\"; CleanRL's ppo_atari.py "
          "where it is silent",
          ppo_defaults(env).to_json()};
}

Preset ppo_mujoco_preset(const char* name, const std::string& env) {
  return {name, "ppo",
          "the paper's Appendix A, Table \"Brax MuJoCo (PPO) hyperparameters\" (HalfCheetah's "
          "column), 64 envs and 1M steps for a 2-core CPU; CleanRL's ppo_continuous_action.py "
          "where it is silent",
          ppo_mujoco_defaults(env).to_json()};
}

Preset ppo_humanoid_preset() {
  return {"humanoid-ppo", "ppo",
          "the paper's Appendix A, Table \"Brax MuJoCo (PPO) hyperparameters\" (Humanoid's "
          "column), 128 envs and 1M steps for a 2-core CPU; CleanRL's ppo_continuous_action.py "
          "where it is silent",
          ppo_humanoid_defaults().to_json()};
}

Preset ppo_reacher_preset() {
  return {"reacher-ppo", "ppo",
          "the paper's Appendix A, Table \"Brax MuJoCo (PPO) hyperparameters\" (Reacher's column) "
          "on Gymnasium's Reacher-v4 task (action repeat 1, 50-step episodes), 64 envs and 1M "
          "steps for a 2-core CPU; CleanRL's ppo_continuous_action.py where it is silent",
          ppo_reacher_defaults().to_json()};
}

Preset ppo_pusher_preset() {
  return {"pusher-ppo", "ppo",
          "the paper's Appendix A, Table \"Brax MuJoCo (PPO) hyperparameters\" (Pusher's "
          "column, episodes of Pusher-v4's 100 steps), 64 envs and 1M steps for a 2-core CPU; "
          "CleanRL's ppo_continuous_action.py where it is silent",
          ppo_pusher_defaults().to_json()};
}

Preset pqn_preset(const char* name, const std::string& env) {
  return {name, "pqn",
          "purejaxql's pqn_minatar.py and its MinAtar config, on MinAtar's default variant, with "
          "the paper's evaluation protocol",
          pqn_defaults(env).to_json()};
}

std::vector<AgentEntry>& agents() {
  static std::vector<AgentEntry> table = {
      agent_entry<DqnExperiment, train_dqn, restore_dqn>("dqn"),
      agent_entry<PpoExperiment, train_ppo, restore_ppo>("ppo"),
      agent_entry<PqnExperiment, train_pqn, restore_pqn>("pqn"),
  };
  return table;
}

std::vector<Preset>& preset_table() {
  static std::vector<Preset> table = {
      {"cartpole-dqn", "dqn", "the paper's Appendix A, Table \"Classic Control DQN hyperparameters\"",
       dqn_preset("CartPole-v1")},
      {"acrobot-dqn", "dqn", "the paper's Appendix A, Table \"Classic Control DQN hyperparameters\"",
       dqn_preset("Acrobot-v1")},
      // The table has one set of values for the five games: minatar-ppo is Breakout (another
      // game with env=...), and one preset per game names its env for sweeps, whose grid is
      // preset x k x seed. MinAtar's default variant: sticky actions 0.1, minimal action set.
      // Where the table is silent, CleanRL's ppo_atari.py (rl/agents/ppo_config.hpp).
      ppo_preset("minatar-ppo", "Breakout-MinAtar"),
      ppo_preset("breakout-ppo", "Breakout-MinAtar"),
      ppo_preset("spaceinvaders-ppo", "SpaceInvaders-MinAtar"),
      ppo_preset("freeway-ppo", "Freeway-MinAtar"),
      ppo_preset("asterix-ppo", "Asterix-MinAtar"),
      ppo_preset("seaquest-ppo", "Seaquest-MinAtar"),
      // Continuous PPO on MuJoCo, one preset per task (rl/agents/ppo_config.cpp: the values,
      // and why the envs and the budget are what they are); mujoco-ppo is HalfCheetah.
      ppo_mujoco_preset("mujoco-ppo", "HalfCheetah-v4"),
      ppo_mujoco_preset("halfcheetah-ppo", "HalfCheetah-v4"),
      ppo_mujoco_preset("hopper-ppo", "Hopper-v4"),
      ppo_mujoco_preset("walker2d-ppo", "Walker2d-v4"),
      // Humanoid has its own column of the table (rl/agents/ppo_config.cpp).
      ppo_humanoid_preset(),
      ppo_reacher_preset(),
      // Pusher's own column of the table (rl/agents/ppo_config.cpp: ppo_pusher_defaults).
      ppo_pusher_preset(),
      // purejaxql's MinAtar config has one set of values for every game: minatar-pqn is
      // Breakout (another game with env=...), and one preset per game names its env for sweeps.
      pqn_preset("minatar-pqn", "Breakout-MinAtar"),
      pqn_preset("breakout-pqn", "Breakout-MinAtar"),
      pqn_preset("spaceinvaders-pqn", "SpaceInvaders-MinAtar"),
      pqn_preset("freeway-pqn", "Freeway-MinAtar"),
      pqn_preset("asterix-pqn", "Asterix-MinAtar"),
      pqn_preset("seaquest-pqn", "Seaquest-MinAtar"),
  };
  return table;
}

}  // namespace

const std::vector<Preset>& presets() { return preset_table(); }

void register_agent(AgentEntry agent, const std::vector<Preset>& agent_presets) {
  for (const AgentEntry& a : agents())
    if (a.name == agent.name)
      throw std::logic_error("register_agent: agent '" + a.name + "' exists");
  for (const Preset& p : agent_presets) {
    if (p.agent != agent.name)
      throw std::logic_error("register_agent: preset '" + p.name + "' names agent '" + p.agent +
                             "', not '" + agent.name + "'");
    for (const Preset& q : presets())
      if (q.name == p.name)
        throw std::logic_error("register_agent: preset '" + p.name + "' exists");
  }
  agents().push_back(std::move(agent));
  preset_table().insert(preset_table().end(), agent_presets.begin(), agent_presets.end());
}

std::string preset_names() {
  std::string s;
  for (const Preset& p : presets()) s += (s.empty() ? "" : ", ") + p.name;
  return s;
}

const Preset& find_preset(const std::string& name) {
  for (const Preset& p : presets())
    if (p.name == name) return p;
  throw InputError("unknown preset '" + name + "'; accepted: " + preset_names());
}

const AgentEntry& find_agent(const std::string& name) {
  std::string known;
  for (const AgentEntry& a : agents()) {
    if (a.name == name) return a;
    known += (known.empty() ? "" : ", ") + a.name;
  }
  throw InputError("unknown algorithm '" + name + "'; accepted: " + known);
}

ResolvedConfig resolve_config(const ConfigRequest& request) {
  ResolvedConfig r;
  nlohmann::json flat;
  bool k_given = false;
  auto apply = [&](const std::string& key_value) {
    apply_override(flat, key_value);
    k_given = k_given || key_value.rfind("k=", 0) == 0;
  };
  // 1. The preset, or a config file (a run's config.json, or overrides of the preset).
  nlohmann::json file;
  if (!request.config_file.empty()) {
    std::string text;
    try {
      text = read_file(request.config_file);
    } catch (const std::exception& e) {
      throw InputError(std::string("--config: ") + e.what());
    }
    try {
      file = nlohmann::json::parse(text);
    } catch (const nlohmann::json::exception& e) {
      throw InputError("--config " + request.config_file + " is not valid JSON: " + e.what());
    }
    if (!file.is_object())
      throw InputError("--config " + request.config_file + " holds " + file.dump() +
                       "; expected a JSON object");
  }
  const bool run_file = file.contains("algorithm") && file.contains("config");
  if (run_file) {
    if (!request.preset.empty())
      throw InputError("--config " + request.config_file + " is a run's config.json, which "
                       "holds its whole config: drop --preset");
    r.agent = file.at("algorithm").get<std::string>();
    flat = file.at("config");
    if (file.contains("seed")) r.seed = file.at("seed").get<uint64_t>();
    k_given = true;  // a run's config records the k it ran with
  } else {
    const Preset& p = find_preset(request.preset.empty() ? "cartpole-dqn" : request.preset);
    r.agent = p.agent;
    flat = p.config;
    for (auto it = file.begin(); it != file.end(); ++it) {
      const nlohmann::json& v = it.value();
      apply(it.key() + "=" + (v.is_string() ? v.get<std::string>() : v.dump()));
    }
  }
  const AgentEntry& agent = find_agent(r.agent);
  // 2. The overrides.
  for (const std::string& kv : request.overrides) apply(kv);
  // 3. The baseline has no bottleneck: k is D.
  if (flat.value("projection", "") == "none" && !k_given) flat["k"] = flat.at("encoder_width");
  // 4. Parse and validate.
  r.config = agent.canonical(flat);
  return r;
}

SavedAgent restore_run(const std::string& run_dir) {
  const std::string file = run_dir + "/config.json";
  if (!std::filesystem::is_directory(run_dir) || !std::filesystem::exists(file))
    throw InputError(run_dir + " is not a run directory (no " + file + "); expected a directory "
                     "that `orthorl train --out` or a sweep wrote");
  const ResolvedConfig c = resolve_config({"", file, {}});
  if (!c.seed)
    throw InputError(file + " is not a run's config.json (it holds no seed); expected the one "
                     "`orthorl train` writes");
  return find_agent(c.agent).restore(c.config, *c.seed, run_dir);
}

}  // namespace orthorl::rl
