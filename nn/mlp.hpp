// MLP: Linear layers with an activation between them; optionally a LayerNorm after each
// activated layer, before its activation (purejaxql's PQN: Dense, LayerNorm, ReLU).
// Shapes: x (N, sizes[0]) -> y (N, sizes.back()).
#pragma once

#include <vector>

#include "nn/activation.hpp"
#include "nn/layer_norm.hpp"
#include "nn/linear.hpp"

namespace orthorl::nn {

template <typename T>
struct MLPT {
  std::vector<LinearT<T>> layers;
  Activation activation = Activation::kReLU;
  bool activate_output = false;      // also apply the activation after the last layer
  std::vector<LayerNormT<T>> norms;  // one per activated layer, or none

  MLPT() = default;
  // sizes = {in, hidden..., out}; at least {in, out}. layer_norm_eps > 0: a LayerNorm with this
  // eps after every activated layer.
  MLPT(const std::vector<int>& sizes, Activation act, Init init, Rng& rng, double gain = 1.0,
       bool activate_output = false, double layer_norm_eps = 0);

  Var forward(Tape<T>& t, Var x);
  int in_features() const { return layers.front().in_features(); }
  int out_features() const { return layers.back().out_features(); }

  template <typename F>
  void for_each_param(const std::string& prefix, F&& f) {
    for (size_t i = 0; i < layers.size(); ++i)
      layers[i].for_each_param(join_name(prefix, std::to_string(i)), f);
    for (size_t i = 0; i < norms.size(); ++i)
      norms[i].for_each_param(join_name(prefix, "norm" + std::to_string(i)), f);
  }
};

using MLP = MLPT<float>;

}  // namespace orthorl::nn
