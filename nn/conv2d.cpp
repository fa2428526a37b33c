#include "nn/conv2d.hpp"

#include "autograd/ops.hpp"

namespace orthorl::nn {

template <typename T>
Conv2dT<T>::Conv2dT(int in_channels, int out_channels, int kernel, int stride_, int padding_,
                    Init init, Rng& rng, double gain)
    : weight("weight", Shape{out_channels, in_channels, kernel, kernel}),
      bias("bias", Shape{out_channels}),
      stride(stride_),
      padding(padding_) {
  ORTHORL_CHECK(in_channels >= 1 && out_channels >= 1 && kernel >= 1,
                "Conv2d: channels and kernel must be >= 1");
  init_weight(weight.value, init, rng, gain);
  init_bias(bias.value, init, in_channels * kernel * kernel, rng);
}

template <typename T>
Conv2dT<T> Conv2dT<T>::from_tensors(const TensorT<T>& weight, const TensorT<T>& bias, int stride_,
                                    int padding_) {
  const Shape& w = weight.shape();
  ORTHORL_CHECK(w.rank == 4 && w[0] >= 1 && w[1] >= 1 && w[2] >= 1 && w[3] >= 1,
                "Conv2d::from_tensors: weight " + w.str() +
                    "; accepted: (out_channels, in_channels, KH, KW), all >= 1");
  ORTHORL_CHECK(bias.shape() == Shape{w[0]},
                "Conv2d::from_tensors: bias " + bias.shape().str() + " for weight " + w.str() +
                    "; accepted: (" + std::to_string(w[0]) + "), one per output channel");
  ORTHORL_CHECK(stride_ >= 1 && padding_ >= 0,
                "Conv2d::from_tensors: stride " + std::to_string(stride_) + ", padding " +
                    std::to_string(padding_) + "; accepted: stride >= 1, padding >= 0");
  Conv2dT c;
  c.weight = ParamT<T>("weight", w);
  c.weight.value.array() = weight.array();
  c.bias = ParamT<T>("bias", bias.shape());
  c.bias.value.array() = bias.array();
  c.stride = stride_;
  c.padding = padding_;
  return c;
}

template <typename T>
Var Conv2dT<T>::forward(Tape<T>& t, Var x, bool relu) {
  return autograd::conv2d(t, x, weight.use(t), bias.use(t), stride, padding, relu);
}

template struct Conv2dT<float>;
template struct Conv2dT<double>;

}  // namespace orthorl::nn
