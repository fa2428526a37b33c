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
LayerNormT<T> LayerNormT<T>::from_tensors(const TensorT<T>& gamma, const TensorT<T>& beta,
                                          double eps_) {
  const Shape& g = gamma.shape();
  ORTHORL_CHECK(g.rank == 1 && g[0] >= 1,
                "LayerNorm::from_tensors: gamma " + g.str() + "; accepted: (features), >= 1");
  ORTHORL_CHECK(beta.shape() == g, "LayerNorm::from_tensors: beta " + beta.shape().str() +
                                       " for gamma " + g.str() + "; accepted: " + g.str());
  ORTHORL_CHECK(eps_ > 0,
                "LayerNorm::from_tensors: eps " + std::to_string(eps_) + "; accepted: eps > 0");
  LayerNormT l;
  l.gamma = ParamT<T>("gamma", g);
  l.gamma.value.array() = gamma.array();
  l.beta = ParamT<T>("beta", g);
  l.beta.value.array() = beta.array();
  l.eps = eps_;
  return l;
}

template <typename T>
Var LayerNormT<T>::forward(Tape<T>& t, Var x) {
  return autograd::layer_norm(t, x, gamma.use(t), beta.use(t), eps);
}

template struct LayerNormT<float>;
template struct LayerNormT<double>;

}  // namespace orthorl::nn
