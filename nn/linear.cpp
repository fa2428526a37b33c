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
Var LinearT<T>::forward(Tape<T>& t, Var x, bool relu) {
  const Var w = weight.use(t);
  const Var b = bias.use(t);
  return autograd::linear(t, x, w, b, relu);
}

template struct LinearT<float>;
template struct LinearT<double>;

}  // namespace orthorl::nn
