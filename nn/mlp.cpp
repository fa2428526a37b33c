#include "nn/mlp.hpp"

namespace orthorl::nn {

template <typename T>
MLPT<T>::MLPT(const std::vector<int>& sizes, Activation act, Init init, Rng& rng, double gain,
              bool activate_out)
    : activation(act), activate_output(activate_out) {
  ORTHORL_CHECK(sizes.size() >= 2, "MLP: needs at least {in, out} sizes, got " +
                                       std::to_string(sizes.size()));
  for (size_t i = 0; i + 1 < sizes.size(); ++i)
    layers.emplace_back(sizes[i], sizes[i + 1], init, rng, gain);
}

template <typename T>
Var MLPT<T>::forward(Tape<T>& t, Var x) {
  for (size_t i = 0; i < layers.size(); ++i) {
    const bool activated = i + 1 < layers.size() || activate_output;
    // ReLU runs inside the layer's node (one pass fewer each way); other activations follow it.
    const bool fused = activated && activation == Activation::kReLU;
    x = layers[i].forward(t, x, fused);
    if (activated && !fused) x = activate(t, x, activation);
  }
  return x;
}

template struct MLPT<float>;
template struct MLPT<double>;

}  // namespace orthorl::nn
