// Sequential: layers applied in order, for encoders such as conv -> relu -> flatten -> linear.
// Parameters are named by position: "0.weight", "2.B", ...
#pragma once

#include <variant>
#include <vector>

#include "nn/activation.hpp"
#include "nn/conv2d.hpp"
#include "nn/layer_norm.hpp"
#include "nn/linear.hpp"
#include "nn/mlp.hpp"
#include "nn/ortho_projection.hpp"

namespace orthorl::nn {

template <typename T>
struct SequentialT {
  using Layer = std::variant<LinearT<T>, Conv2dT<T>, LayerNormT<T>, ActivationLayer, FlattenLayer,
                             MLPT<T>, OrthoProjectionT<T>>;
  std::vector<Layer> layers;

  template <typename L>
  SequentialT& add(L layer) {
    layers.emplace_back(std::move(layer));
    return *this;
  }

  Var forward(Tape<T>& t, Var x) {
    for (Layer& l : layers) x = std::visit([&](auto& m) { return m.forward(t, x); }, l);
    return x;
  }

  template <typename F>
  void for_each_param(const std::string& prefix, F&& f) {
    for (size_t i = 0; i < layers.size(); ++i)
      std::visit([&](auto& m) { m.for_each_param(join_name(prefix, std::to_string(i)), f); },
                 layers[i]);
  }
};

using Sequential = SequentialT<float>;

}  // namespace orthorl::nn
