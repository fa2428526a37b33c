// Conv2d: y = conv(x, W) + b.  Shapes: x (N, C, H, W), W (O, C, KH, KW), b (O), y (N, O, H', W');
// the constructor makes a square kernel (KH = KW = K), from_tensors takes any.
#pragma once

#include "nn/init.hpp"
#include "nn/param.hpp"

namespace orthorl::nn {

template <typename T>
struct Conv2dT {
  ParamT<T> weight;  // (O, C, KH, KW)
  ParamT<T> bias;    // (O)
  int stride = 1, padding = 0;

  Conv2dT() = default;
  Conv2dT(int in_channels, int out_channels, int kernel, int stride, int padding, Init init,
          Rng& rng, double gain = 1.0);
  // A Conv2d holding copies of weight (O, C, KH, KW) and bias (O).
  static Conv2dT from_tensors(const TensorT<T>& weight, const TensorT<T>& bias, int stride = 1,
                              int padding = 0);

  Var forward(Tape<T>& t, Var x, bool relu = false);  // relu: relu(conv), fused

  template <typename F>
  void for_each_param(const std::string& prefix, F&& f) {
    f(join_name(prefix, "weight"), weight);
    f(join_name(prefix, "bias"), bias);
  }
};

using Conv2d = Conv2dT<float>;

}  // namespace orthorl::nn
