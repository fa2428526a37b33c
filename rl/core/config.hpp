// Experiment configuration, typed. A run's config has three parts:
//   RunConfig      the env, the budget, evaluation, checkpoints and threads (every agent)
//   NetworkConfig  encoder, bottleneck and heads (every agent)
//   <Agent>Config  the algorithm's own hyperparameters (rl/agents/<agent>_config.hpp)
// Enums are parsed once, here at the edge, from their names; an unknown name is an InputError
// listing the accepted ones. The JSON form (config.json, `--set key=value`, `--config FILE`) is
// one flat object holding every part's keys, each key once, by the names the paper's tables and
// earlier config.json files use.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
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

struct RunConfig {
  std::string env = "CartPole-v1";   // environment id (envs/registry.hpp)
  std::string env_options = "";      // env options, "key=value;key=value" (the env family checks them)
  int64_t total_timesteps = 500000;  // env steps over all training envs
  int num_envs = 10;                 // training envs in the vector env
  int test_envs = 128;               // evaluation episodes per evaluation, run in parallel
  int num_evals = 100;               // evaluations over training
  double test_epsilon = 0.0;         // epsilon-random actions during evaluation (discrete)
  int checkpoint_every_evals = 10;   // write checkpoint/ every this many evaluations
  int threads = 1;                   // threads that step each vector env (ThreadTeam)

  // The env options as key=value strings.
  std::vector<std::string> env_option_list() const;
};

struct NetworkConfig {
  int encoder_layers = 2;            // Linear+activation layers of the MLP encoder
  int encoder_width = 128;           // D, the encoder feature dim
  int conv_filters = 16;             // image observations: filters of the conv before the MLP
  int conv_kernel = 3;               // its square kernel (stride 1, no padding)
  int head_hidden_layers = 0;        // hidden layers of each head
  int head_width = 64;               // their width (unused with 0 hidden layers)
  nn::Activation activation = nn::Activation::kReLU;  // relu or tanh
  nn::Init init = nn::Init::kLecunNormal;             // kernel init (biases zero)
  nn::ProjectionMode projection = nn::ProjectionMode::kFixed;  // none, fixed, trainable, gaussian
  int k = 2;                         // bottleneck dimension; the baseline (none) has k = D
  nn::ProjectionInit projection_init = nn::ProjectionInit::kQr;  // qr, svd or polar
  bool projection_layer_norm = false;  // LayerNorm after the projection (PQN's choice)

  // The width of h: k, or D for the baseline. The one place that rule is written.
  int bottleneck_width() const {
    return projection == nn::ProjectionMode::kNone ? encoder_width : k;
  }
};

NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(RunConfig, env, env_options, total_timesteps,
                                                num_envs, test_envs, num_evals, test_epsilon,
                                                checkpoint_every_evals, threads)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(NetworkConfig, encoder_layers, encoder_width,
                                                conv_filters, conv_kernel, head_hidden_layers,
                                                head_width, activation, init, projection, k,
                                                projection_init, projection_layer_norm)

// Range checks; throw InputError naming the key, its value and what is accepted.
void validate(const RunConfig& c);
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

