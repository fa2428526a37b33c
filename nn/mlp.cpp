#include "nn/mlp.hpp"

namespace orthorl::nn {

template <typename T>
MLPT<T>::MLPT(const std::vector<int>& sizes, Activation act, Init init, Rng& rng, double gain,
              bool activate_out, double layer_norm_eps)
    : activation(act), activate_output(activate_out) {
  ORTHORL_CHECK(sizes.size() >= 2,
                "MLP: needs at least {in, out} sizes, got " + std::to_string(sizes.size()));
  for (size_t i = 0; i + 1 < sizes.size(); ++i)
    layers.emplace_back(sizes[i], sizes[i + 1], init, rng, gain);
  if (layer_norm_eps > 0)
    for (size_t i = 0; i + 1 < sizes.size(); ++i)
      if (i + 2 < sizes.size() || activate_output) norms.emplace_back(sizes[i + 1], layer_norm_eps);
}

template <typename T>
Var MLPT<T>::forward(Tape<T>& t, Var x) {
  for (size_t i = 0; i < layers.size(); ++i) {
    const bool activated = i + 1 < layers.size() || activate_output;
    // ReLU runs inside the layer's node (one pass fewer each way) unless a LayerNorm comes
    // between them; other activations follow it.
    const bool normed = activated && !norms.empty();
    const bool fused = activated && !normed && activation == Activation::kReLU;
    x = layers[i].forward(t, x, fused);
    if (normed) x = norms[i].forward(t, x);
    if (activated && !fused) x = activate(t, x, activation);
  }
  return x;
}

template struct MLPT<float>;
template struct MLPT<double>;

}  // namespace orthorl::nn
