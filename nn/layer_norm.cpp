#include "nn/layer_norm.hpp"

#include "autograd/ops.hpp"

namespace orthorl::nn {

template <typename T>
LayerNormT<T>::LayerNormT(int features, double eps_)
    : gamma("gamma", Shape{features}), beta("beta", Shape{features}), eps(eps_) {
  ORTHORL_CHECK(features >= 1, "LayerNorm: features must be >= 1, got " +
                                   std::to_string(features));
  gamma.value.fill(T(1));
}

template <typename T>
Var LayerNormT<T>::forward(Tape<T>& t, Var x) {
  return autograd::layer_norm(t, x, gamma.use(t), beta.use(t), eps);
}

template struct LayerNormT<float>;
template struct LayerNormT<double>;

}  // namespace orthorl::nn
