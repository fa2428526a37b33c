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
Var Conv2dT<T>::forward(Tape<T>& t, Var x) {
  return autograd::conv2d(t, x, weight.use(t), bias.use(t), stride, padding);
}

template struct Conv2dT<float>;
template struct Conv2dT<double>;

}  // namespace orthorl::nn
