#include "rl/core/network.hpp"

#include <algorithm>

#include "autograd/ops.hpp"

namespace orthorl::rl {

namespace {
// Flax's LayerNorm epsilon, which purejaxql's networks use.
constexpr double kLayerNormEps = 1e-6;
}  // namespace

BottleneckNet::BottleneckNet(const envs::Space& observation_space, const NetworkConfig& c,
                             const std::vector<HeadSpec>& head_specs, uint64_t seed,
                             double encoder_gain) {
  Rng init_rng(seed, Rng::kStreamInit), projection_rng(seed, Rng::kStreamProjection);
  *this = BottleneckNet(observation_space, c, head_specs, init_rng, projection_rng, encoder_gain);
}

BottleneckNet::BottleneckNet(const envs::Space& observation_space, const NetworkConfig& c,
                             const std::vector<HeadSpec>& head_specs, Rng& init_rng,
                             Rng& projection_rng, double encoder_gain) {
  const int k = c.bottleneck_width();
  const std::vector<int>& s = observation_space.shape;
  int encoder_in = observation_space.numel();
  if (observation_space.kind == envs::Space::Kind::kBox && s.size() == 3) {
    // An image (H, W, C): the conv first, its flattened output into the MLP.
    height = s[0], width = s[1], channels = s[2];
    const int kernel = c.conv_kernel;
    if (kernel > height || kernel > width)
      throw InputError(
          "conv_kernel = " + std::to_string(kernel) + " for observations of shape (" +
          std::to_string(height) + "," + std::to_string(width) + "," + std::to_string(channels) +
          "); accepted: 1 <= conv_kernel <= " + std::to_string(std::min(height, width)));
    conv = nn::Conv2d(channels, c.conv_filters, kernel, 1, 0, c.init, init_rng, encoder_gain);
    encoder_in = c.conv_filters * (height - kernel + 1) * (width - kernel + 1);
    if (c.encoder_layer_norm) conv_norm = nn::LayerNorm(c.conv_filters, kLayerNormEps);
  }
  std::vector<int> sizes = {encoder_in};
  for (int i = 0; i < c.encoder_layers; ++i) sizes.push_back(c.encoder_width);
  encoder = nn::MLP(sizes, c.activation, c.init, init_rng, encoder_gain, true,
                    c.encoder_layer_norm ? kLayerNormEps : 0.0);
  projection = nn::OrthoProjection(c.encoder_width, k, c.projection, c.projection_init,
                                   projection_rng, c.projection_layer_norm);
  for (const HeadSpec& spec : head_specs) {
    std::vector<int> widths = {k};
    for (int i = 0; i < c.head_hidden_layers; ++i) widths.push_back(c.head_width);
    widths.push_back(spec.outputs);
    heads.push_back({spec.name, nn::MLP(widths, c.activation, c.init, init_rng, spec.gain), {}});
    if (spec.log_std) {
      heads.back().log_std = nn::Param("log_std", Shape{1, spec.outputs});
      heads.back().log_std->value.fill(float(*spec.log_std));
    }
  }
}

BottleneckNet::Features BottleneckNet::features(Tape<float>& t, Var obs) {
  Var x = obs;
  if (conv) {
    // (N, H W C) -> (N, H, W, C) -> (N, C, H, W) -> conv, ReLU -> (N, F H' W').
    const int n = t.value(obs).dim(0);
    x = autograd::permute(t, autograd::reshape(t, x, Shape{n, height, width, channels}),
                          {0, 3, 1, 2});
    if (!conv_norm) {
      // relu(conv) in one node; the encoder's first linear reads it as (N, F H' W') in place.
      x = conv->forward(t, x, true);
    } else {
      x = conv->forward(t, x);
      // LayerNorm over F at each position: (N, F, H', W') -> (N H' W', F) -> back to (N, ...).
      const Shape s = t.value(x).shape();
      x = autograd::permute(t, x, {0, 2, 3, 1});
      x = autograd::reshape(t, x, Shape{n * s[2] * s[3], s[1]});
      x = autograd::reshape(t, conv_norm->forward(t, x), Shape{n, s[1] * s[2] * s[3]});
      x = autograd::relu(t, x);
    }
  }
  Features f;
  f.z = encoder.forward(t, x);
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
