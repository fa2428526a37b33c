// Linear: y = x W + b, or relu(x W + b) fused into the same node (autograd::linear).
// Shapes: x (N, in), W (in, out), b (out), y (N, out).
#pragma once

#include "nn/init.hpp"
#include "nn/param.hpp"

namespace orthorl::nn {

template <typename T>
struct LinearT {
  ParamT<T> weight;  // (in, out)
  ParamT<T> bias;    // (out)

  LinearT() = default;
  LinearT(int in, int out, Init init, Rng& rng, double gain = 1.0);
  // A Linear holding copies of weight (in, out) and bias (out). weight is (in, out), the
  // transpose of PyTorch's nn.Linear.weight (out, in).
  static LinearT from_tensors(const TensorT<T>& weight, const TensorT<T>& bias);

  Var forward(Tape<T>& t, Var x, bool relu = false);
  int in_features() const { return weight.value.dim(0); }
  int out_features() const { return weight.value.dim(1); }

  template <typename F>
  void for_each_param(const std::string& prefix, F&& f) {
    f(join_name(prefix, "weight"), weight);
    f(join_name(prefix, "bias"), bias);
  }
};

using Linear = LinearT<float>;

}  // namespace orthorl::nn
