// Parameter initialisers. Shapes: a weight is (fan_in, fan_out) for Linear (y = x W + b) and
// (O, C, KH, KW) for Conv2d (fan_in = C KH KW, fan_out = O KH KW).
#pragma once

#include <string>

#include "tensor/rng.hpp"
#include "tensor/tensor.hpp"

namespace orthorl::nn {

enum class Init {
  kOrthogonal,    // orthonormal rows or columns of a QR'd Gaussian, times gain
  kXavierUniform, // U(-a, a), a = gain sqrt(6 / (fan_in + fan_out))
  kLecunNormal,   // N(0, 1 / fan_in) truncated at 2 sigma (Flax's default kernel init)
  kTorchDefault,  // PyTorch's Linear/Conv default: U(-1/sqrt(fan_in), 1/sqrt(fan_in))
  kZeros,
};

Init parse_init(const std::string& name);  // "orthogonal", "xavier_uniform", "lecun_normal", ...
std::string to_string(Init init);

// Fills w in place; fan_in and fan_out follow the shape conventions above.
template <typename T>
void init_weight(TensorT<T>& w, Init init, Rng& rng, double gain = 1.0);
// Biases: zeros, except kTorchDefault, which draws U(-1/sqrt(fan_in), 1/sqrt(fan_in)).
template <typename T>
void init_bias(TensorT<T>& b, Init init, int fan_in, Rng& rng);

}  // namespace orthorl::nn
