#include "nn/linear.hpp"

#include "autograd/ops.hpp"

namespace orthorl::nn {

template <typename T>
LinearT<T>::LinearT(int in, int out, Init init, Rng& rng, double gain)
    : weight("weight", Shape{in, out}), bias("bias", Shape{out}) {
  ORTHORL_CHECK(in >= 1 && out >= 1, "Linear: in " + std::to_string(in) + ", out " +
                                         std::to_string(out) + "; both must be >= 1");
  init_weight(weight.value, init, rng, gain);
  init_bias(bias.value, init, in, rng);
}

template <typename T>
LinearT<T> LinearT<T>::from_tensors(const TensorT<T>& weight, const TensorT<T>& bias) {
  const Shape& w = weight.shape();
  ORTHORL_CHECK(w.rank == 2 && w[0] >= 1 && w[1] >= 1,
                "Linear::from_tensors: weight " + w.str() + "; accepted: (in, out), both >= 1");
  ORTHORL_CHECK(bias.shape() == Shape{w[1]}, "Linear::from_tensors: bias " + bias.shape().str() +
                                                 " for weight " + w.str() + "; accepted: (" +
                                                 std::to_string(w[1]) + "), one per output");
  LinearT l;
  l.weight = ParamT<T>("weight", w);
  l.weight.value.array() = weight.array();
  l.bias = ParamT<T>("bias", bias.shape());
  l.bias.value.array() = bias.array();
  return l;
}

template <typename T>
Var LinearT<T>::forward(Tape<T>& t, Var x, bool relu) {
  const Var w = weight.use(t);
  const Var b = bias.use(t);
  return autograd::linear(t, x, w, b, relu);
}

template struct LinearT<float>;
template struct LinearT<double>;

}  // namespace orthorl::nn
