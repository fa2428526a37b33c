#include "rl/q_network.hpp"

namespace orthorl::rl {

namespace {
std::vector<int> encoder_sizes(int obs_size, const DqnConfig& c) {
  std::vector<int> s = {obs_size};
  for (int i = 0; i < c.encoder_layers; ++i) s.push_back(c.encoder_width);
  return s;
}
std::vector<int> head_sizes(int k, int num_actions, const DqnConfig& c) {
  std::vector<int> s = {k};
  for (int i = 0; i < c.head_hidden_layers; ++i) s.push_back(c.head_width);
  s.push_back(num_actions);
  return s;
}
}  // namespace

QNetwork::QNetwork(int obs_size, int num_actions, const DqnConfig& c, Rng& init_rng,
                   Rng& projection_rng) {
  const auto act = nn::parse_activation(c.activation);
  const auto init = nn::parse_init(c.init);
  const auto mode = nn::parse_projection_mode(c.projection);
  const int k = mode == nn::ProjectionMode::kNone ? c.encoder_width : c.k;
  encoder = nn::MLP(encoder_sizes(obs_size, c), act, init, init_rng, 1.0, true);
  projection = nn::OrthoProjection(c.encoder_width, k, mode,
                                   nn::parse_projection_init(c.projection_init), projection_rng,
                                   c.projection_layer_norm);
  head = nn::MLP(head_sizes(k, num_actions, c), act, init, init_rng);
}

QNetwork::Out QNetwork::forward(Tape<float>& t, Var obs) {
  Out o;
  o.z = encoder.forward(t, obs);
  o.h = projection.forward(t, o.z);
  o.q = head.forward(t, o.h);
  return o;
}

QNetwork QNetwork::frozen_copy() const {
  QNetwork copy = *this;
  copy.for_each_param("", [](const std::string&, nn::Param& p) { p.trainable = false; });
  return copy;
}

void QNetwork::update_from(QNetwork& online, double tau) {
  std::vector<nn::Param*> mine, theirs;
  for_each_param("", [&](const std::string&, nn::Param& p) { mine.push_back(&p); });
  online.for_each_param("", [&](const std::string&, nn::Param& p) { theirs.push_back(&p); });
  for (size_t i = 0; i < mine.size(); ++i) {
    if (tau >= 1.0) {
      mine[i]->value.array() = theirs[i]->value.array();
    } else {
      mine[i]->value.array() =
          float(tau) * theirs[i]->value.array() + float(1.0 - tau) * mine[i]->value.array();
    }
  }
}

}  // namespace orthorl::rl
