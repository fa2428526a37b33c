#include "rl/core/config.hpp"

#include <sstream>

#include "envs/registry.hpp"
#include "rl/core/overrides.hpp"

namespace orthorl::nn {

namespace {
template <typename E, typename Parse>
void enum_from_json(const nlohmann::json& j, E& out, Parse parse) {
  if (!j.is_string()) throw InputError("config: expected a name, got " + j.dump());
  out = parse(j.get<std::string>());
}
}  // namespace

void to_json(nlohmann::json& j, Activation a) { j = to_string(a); }
void from_json(const nlohmann::json& j, Activation& a) { enum_from_json(j, a, parse_activation); }
void to_json(nlohmann::json& j, Init i) { j = to_string(i); }
void from_json(const nlohmann::json& j, Init& i) { enum_from_json(j, i, parse_init); }
void to_json(nlohmann::json& j, ProjectionMode m) { j = to_string(m); }
void from_json(const nlohmann::json& j, ProjectionMode& m) {
  enum_from_json(j, m, parse_projection_mode);
}
void to_json(nlohmann::json& j, ProjectionInit i) { j = to_string(i); }
void from_json(const nlohmann::json& j, ProjectionInit& i) {
  enum_from_json(j, i, parse_projection_init);
}

}  // namespace orthorl::nn

namespace orthorl::rl {

std::string to_string(KeySource s) {
  switch (s) {
    case KeySource::kPaper: return "paper";
    case KeySource::kPurejaxrl: return "purejaxrl";
    case KeySource::kCleanRL: return "cleanrl";
    case KeySource::kPurejaxql: return "purejaxql";
    case KeySource::kOurs: return "ours";
  }
  return "?";
}

std::vector<std::string> RunConfig::env_option_list() const {
  std::vector<std::string> kv;
  std::stringstream ss(env_options);
  for (std::string item; std::getline(ss, item, ';');)
    if (!item.empty()) kv.push_back(item);
  return kv;
}

void require_config(bool ok, const std::string& what) {
  if (!ok) throw InputError("config: " + what);
}

void require_discrete_actions(const RunConfig& c, const std::string& agent) {
  const envs::Space actions =
      envs::make(c.env, envs::EnvOptions::parse(c.env_option_list()))->action_space();
  if (actions.kind != envs::Space::Kind::kDiscrete)
    throw InputError("config: env " + c.env + " has " + actions.str() + " actions; " + agent +
                     " needs a discrete action space");
}

void validate(const RunConfig& c) {
  const auto options = c.env_option_list();
  envs::make(c.env, envs::EnvOptions::parse(options));  // throws naming the id or the option
  require_config(c.total_timesteps >= 1,
                 "total_timesteps must be >= 1, got " + std::to_string(c.total_timesteps));
  require_config(c.num_envs >= 1, "num_envs must be >= 1, got " + std::to_string(c.num_envs));
  require_config(c.test_envs >= 1 && c.num_evals >= 1, "test_envs and num_evals must be >= 1");
  require_config(c.test_epsilon >= 0 && c.test_epsilon <= 1, "test_epsilon must be in [0, 1]");
  require_config(c.checkpoint_every_evals >= 1, "checkpoint_every_evals must be >= 1");
  require_config(c.threads >= 1, "threads must be >= 1, got " + std::to_string(c.threads));
}

void validate(const NetworkConfig& c) {
  require_config(c.encoder_layers >= 1 && c.encoder_width >= 1,
                 "encoder_layers and encoder_width must be >= 1");
  require_config(c.conv_filters >= 1 && c.conv_kernel >= 1,
                 "conv_filters and conv_kernel must be >= 1");
  require_config(c.head_hidden_layers >= 0 && c.head_width >= 1,
                 "head_hidden_layers must be >= 0 and head_width >= 1");
  const bool orthonormal = c.projection == nn::ProjectionMode::kFixed ||
                           c.projection == nn::ProjectionMode::kTrainable;
  require_config(orthonormal || c.projection_init == nn::ProjectionInit::kQr,
                 "projection_init " + nn::to_string(c.projection_init) +
                     " has no effect with projection " + nn::to_string(c.projection) +
                     " (only fixed and trainable draw an orthonormal B); "
                     "leave it at qr");
  if (c.projection == nn::ProjectionMode::kNone) {
    require_config(c.k == c.encoder_width, "k = " + std::to_string(c.k) +
                                               " with projection none: the baseline has no "
                                               "bottleneck, so k is the encoder width D = " +
                                               std::to_string(c.encoder_width) +
                                               "; leave k unset or choose a projection");
  } else {
    require_config(c.k >= 1 && c.k <= c.encoder_width,
                   "k = " + std::to_string(c.k) + " with D = encoder_width = " +
                       std::to_string(c.encoder_width) + "; accepted: 1 <= k <= D");
  }
}

void check_known_keys(const nlohmann::json& given, const nlohmann::json& known) {
  if (!given.is_object()) throw InputError("config: expected a JSON object, got " + given.dump());
  for (auto it = given.begin(); it != given.end(); ++it)
    if (!known.contains(it.key()))
      throw InputError("unknown config key '" + it.key() + "'; accepted: " + key_list(known));
}

}  // namespace orthorl::rl
