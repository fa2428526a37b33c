// Experiment configuration, typed. A run's config has three parts:
//   RunConfig      the env, the budget, evaluation, checkpoints and threads (every agent)
//   NetworkConfig  encoder, bottleneck and heads (every agent)
//   <Agent>Config  the algorithm's own hyperparameters (rl/agents/<agent>_config.hpp)
// Enums are parsed once, here at the edge, from their names; an unknown name is an InputError
// listing the accepted ones. The JSON form (config.json, `--set key=value`, `--config FILE`) is
// one flat object holding every part's keys, each key once, by the names the paper's tables and
// earlier config.json files use.
#pragma once

#include <concepts>
#include <nlohmann/json.hpp>
#include <string>
#include <type_traits>
#include <vector>

#include "nn/activation.hpp"
#include "nn/init.hpp"
#include "nn/ortho_projection.hpp"
#include "tensor/error.hpp"

// Enums as their names in JSON (found by ADL); an unknown name is an InputError.
namespace orthorl::nn {
void to_json(nlohmann::json& j, Activation a);
void from_json(const nlohmann::json& j, Activation& a);
void to_json(nlohmann::json& j, Init i);
void from_json(const nlohmann::json& j, Init& i);
void to_json(nlohmann::json& j, ProjectionMode m);
void from_json(const nlohmann::json& j, ProjectionMode& m);
void to_json(nlohmann::json& j, ProjectionInit i);
void from_json(const nlohmann::json& j, ProjectionInit& i);
}  // namespace orthorl::nn

namespace orthorl::rl {

// Where a key's default comes from, as `train --help` says: the paper's appendix table,
// purejaxrl (which the paper's DQN follows), CleanRL (where the PPO table is silent), purejaxql
// (its MinAtar PQN, which the paper's PQN follows), or our choice where all are silent.
enum class KeySource { kPaper, kPurejaxrl, kCleanRL, kPurejaxql, kOurs };
std::string to_string(KeySource s);  // "paper", "purejaxrl", "cleanrl", "purejaxql", "ours"

// One key of a flat config: its name, one line on what it means, where its default comes from.
struct KeyDoc {
  std::string name, doc;
  KeySource source;
};

// Every config part names its keys once, in its for_each_key(part, f), which calls
// f(name, member, doc, source) for each key in order. The JSON form, the key list of error
// messages and `train --help` all come from it, so that no second table can drift.

struct RunConfig {
  std::string env = "CartPole-v1";
  std::string env_options = "";
  int64_t total_timesteps = 500000;
  int num_envs = 10;
  int test_envs = 128;
  int num_evals = 100;
  double test_epsilon = 0.0;
  int checkpoint_every_evals = 10;
  int threads = 1;

  // The env options as key=value strings.
  std::vector<std::string> env_option_list() const;
};

template <typename C, typename F>
  requires std::same_as<std::remove_const_t<C>, RunConfig>
void for_each_key(C& c, F&& f) {
  using enum KeySource;
  f("env", c.env, "environment id (orthorl env list)", kPaper);
  f("env_options", c.env_options,
    "env options, \"key=value;key=value\" (the env family checks them)", kOurs);
  f("total_timesteps", c.total_timesteps,
    "env steps over all training envs; the *_fraction schedules scale with it", kPaper);
  f("num_envs", c.num_envs, "training envs in the vector env", kPaper);
  f("test_envs", c.test_envs, "greedy episodes per evaluation, run in parallel", kPaper);
  f("num_evals", c.num_evals, "evaluations over training, one every total_timesteps / num_evals",
    kPaper);
  f("test_epsilon", c.test_epsilon, "epsilon-random actions during evaluation (discrete)", kPaper);
  f("checkpoint_every_evals", c.checkpoint_every_evals,
    "write checkpoint/ every this many evaluations", kOurs);
  f("threads", c.threads,
    "threads that step each vector env and share an update's large products (the same bytes at "
    "any count)",
    kOurs);
}

struct NetworkConfig {
  int encoder_layers = 2;
  int encoder_width = 128;
  int conv_filters = 16;
  int conv_kernel = 3;
  int head_hidden_layers = 0;
  int head_width = 64;
  nn::Activation activation = nn::Activation::kReLU;
  nn::Init init = nn::Init::kLecunNormal;
  nn::ProjectionMode projection = nn::ProjectionMode::kFixed;
  int k = 2;
  nn::ProjectionInit projection_init = nn::ProjectionInit::kQr;
  bool projection_layer_norm = false;
  bool encoder_layer_norm = false;

  // The width of h: k, or D for the baseline. The one place that rule is written.
  int bottleneck_width() const {
    return projection == nn::ProjectionMode::kNone ? encoder_width : k;
  }
};

template <typename C, typename F>
  requires std::same_as<std::remove_const_t<C>, NetworkConfig>
void for_each_key(C& c, F&& f) {
  using enum KeySource;
  f("encoder_layers", c.encoder_layers,
    "Linear+activation layers of the MLP encoder (the table says \"Linear\")", kOurs);
  f("encoder_width", c.encoder_width, "D, the encoder feature dim (the width of z)", kPaper);
  f("conv_filters", c.conv_filters,
    "image observations: filters of the conv before the MLP encoder", kPaper);
  f("conv_kernel", c.conv_kernel, "its square kernel size (stride 1, no padding)", kPaper);
  f("head_hidden_layers", c.head_hidden_layers,
    "hidden layers of each head (0: one Linear k -> |A|)", kPaper);
  f("head_width", c.head_width,
    "their width (the table's Q-head feature dim; unused with 0 layers)", kPaper);
  f("activation", c.activation, "relu, tanh or identity", kPaper);
  f("init", c.init,
    "kernel init, biases zero (lecun_normal: Flax's default); orthogonal, xavier_uniform, "
    "torch_default or zeros", kPurejaxrl);
  f("projection", c.projection, "none (the baseline), fixed, trainable or gaussian", kPaper);
  f("k", c.k,
    "bottleneck dimension, the width of h = B^T z (2: the paper's k_min on Classic Control); "
    "D with projection none", kOurs);
  f("projection_init", c.projection_init, "how an orthonormal B is drawn: qr, svd or polar",
    kPaper);
  f("projection_layer_norm", c.projection_layer_norm, "LayerNorm after the projection", kOurs);
  f("encoder_layer_norm", c.encoder_layer_norm,
    "LayerNorm (eps 1e-6) after the conv, over its channels, and after each encoder layer, "
    "before the activation (the PQN presets: purejaxql's pqn_minatar.py)", kOurs);
}

// The JSON form of each part: an object with every key of for_each_key; from JSON, missing keys
// keep their defaults.
template <typename C>
void keys_to_json(nlohmann::json& j, const C& c) {
  j = nlohmann::json::object();
  for_each_key(c, [&](const char* name, const auto& member, const char*, KeySource) {
    j[name] = member;
  });
}
template <typename C>
void keys_from_json(const nlohmann::json& j, C& c) {
  c = C{};
  for_each_key(c, [&](const char* name, auto& member, const char*, KeySource) {
    if (j.contains(name)) j.at(name).get_to(member);
  });
}
template <typename C>
void append_key_docs(std::vector<KeyDoc>& out) {
  const C c{};
  for_each_key(c, [&](const char* name, const auto&, const char* doc, KeySource source) {
    out.push_back({name, doc, source});
  });
}

inline void to_json(nlohmann::json& j, const RunConfig& c) { keys_to_json(j, c); }
inline void from_json(const nlohmann::json& j, RunConfig& c) { keys_from_json(j, c); }
inline void to_json(nlohmann::json& j, const NetworkConfig& c) { keys_to_json(j, c); }
inline void from_json(const nlohmann::json& j, NetworkConfig& c) { keys_from_json(j, c); }

// A range check of an agent's validate(): InputError "config: <what>" unless ok, where what names
// the key, its value and what is accepted.
void require_config(bool ok, const std::string& what);
// Range checks; throw InputError naming the key, its value and what is accepted.
void validate(const RunConfig& c);
// After validate(c): InputError unless c's env has a Discrete action space, naming the env, its
// actions and the agent that needs them.
void require_discrete_actions(const RunConfig& c, const std::string& agent);
void validate(const NetworkConfig& c);

// A whole experiment config of one agent: its three parts, flat in JSON.
template <typename AlgoConfig>
struct ExperimentConfig {
  RunConfig run;
  NetworkConfig network;
  AlgoConfig algo;

  nlohmann::json to_json() const {
    nlohmann::json j = run;
    j.update(nlohmann::json(network));
    j.update(nlohmann::json(algo));
    return j;
  }
  // From a flat object: every key must belong to one part (InputError listing the keys
  // otherwise); missing keys keep their defaults.
  static ExperimentConfig from_json(const nlohmann::json& j);
  // Every key of the three parts, in the order of the JSON form's parts.
  static std::vector<KeyDoc> key_docs() {
    std::vector<KeyDoc> docs;
    append_key_docs<RunConfig>(docs);
    append_key_docs<NetworkConfig>(docs);
    append_key_docs<AlgoConfig>(docs);
    return docs;
  }
};

// Throws InputError naming the unknown key of `given` and listing `known`'s keys.
void check_known_keys(const nlohmann::json& given, const nlohmann::json& known);
// Runs f, turning nlohmann's type errors into an InputError that names the config.
template <typename F>
auto parse_config_json(F&& f) -> decltype(f());

template <typename AlgoConfig>
ExperimentConfig<AlgoConfig> ExperimentConfig<AlgoConfig>::from_json(const nlohmann::json& j) {
  check_known_keys(j, ExperimentConfig{}.to_json());
  return parse_config_json([&] {
    ExperimentConfig c;
    c.run = j.get<RunConfig>();
    c.network = j.get<NetworkConfig>();
    c.algo = j.get<AlgoConfig>();
    return c;
  });
}

template <typename F>
auto parse_config_json(F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const nlohmann::json::exception& e) {
    throw InputError(std::string("config: ") + e.what());
  }
}

}  // namespace orthorl::rl

