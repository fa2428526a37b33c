#include "rl/core/network.hpp"

namespace orthorl::rl {

BottleneckNet::BottleneckNet(const envs::Space& observation_space, const NetworkConfig& c,
                             const std::vector<Head>& head_specs, Rng& init_rng,
                             Rng& projection_rng) {
  const int k = c.bottleneck_width();
  std::vector<int> sizes = {observation_space.numel()};
  for (int i = 0; i < c.encoder_layers; ++i) sizes.push_back(c.encoder_width);
  encoder = nn::MLP(sizes, c.activation, c.init, init_rng, 1.0, true);
  projection = nn::OrthoProjection(c.encoder_width, k, c.projection, c.projection_init,
                                   projection_rng, c.projection_layer_norm);
  for (const Head& spec : head_specs) {
    std::vector<int> s = {k};
    for (int i = 0; i < c.head_hidden_layers; ++i) s.push_back(c.head_width);
    s.push_back(spec.outputs);
    head_names.push_back(spec.name);
    heads.emplace_back(s, c.activation, c.init, init_rng);
  }
}

BottleneckNet::Features BottleneckNet::features(Tape<float>& t, Var obs) {
  Features f;
  f.z = encoder.forward(t, obs);
  f.h = projection.forward(t, f.z);
  return f;
}

BottleneckNet BottleneckNet::frozen_copy() const {
  BottleneckNet copy = *this;
  copy.for_each_param("", [](const std::string&, nn::Param& p) { p.trainable = false; });
  return copy;
}

void polyak_update(const std::vector<nn::Param*>& target, const std::vector<nn::Param*>& online,
                   double tau) {
  ORTHORL_CHECK(target.size() == online.size(), "polyak_update: networks of different sizes");
  for (size_t i = 0; i < target.size(); ++i) {
    auto t = target[i]->value.array();
    const auto o = online[i]->value.array();
    if (tau >= 1.0) {
      t = o;
    } else {
      t = float(tau) * o + float(1.0 - tau) * t;
    }
  }
}

}  // namespace orthorl::rl
