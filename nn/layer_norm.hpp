// LayerNorm over the last axis with a learned scale and shift.
// Shapes: x (N, F), gamma and beta (F).
#pragma once

#include "nn/param.hpp"

namespace orthorl::nn {

template <typename T>
struct LayerNormT {
  ParamT<T> gamma;  // (F), initialised to 1
  ParamT<T> beta;   // (F), initialised to 0
  double eps = 1e-5;

  LayerNormT() = default;
  explicit LayerNormT(int features, double eps = 1e-5);
  // A LayerNorm holding copies of gamma (F) and beta (F).
  static LayerNormT from_tensors(const TensorT<T>& gamma, const TensorT<T>& beta,
                                 double eps = 1e-5);

  Var forward(Tape<T>& t, Var x);

  template <typename F>
  void for_each_param(const std::string& prefix, F&& f) {
    f(join_name(prefix, "gamma"), gamma);
    f(join_name(prefix, "beta"), beta);
  }
};

using LayerNorm = LayerNormT<float>;

}  // namespace orthorl::nn
