// Composite ops: built only from the primitives, so their gradients come for free and are
// checked by the same finite-difference tests as everything else.
#include <limits>

#include "autograd/ops.hpp"

namespace orthorl::autograd {

// y = 1 / (1 + e^-x) = (1 + tanh(x / 2)) / 2, the form that never overflows
template <typename T>
Var sigmoid(Tape<T>& t, Var x) {
  return mul_scalar(t, add_scalar(t, tanh(t, mul_scalar(t, x, 0.5)), 1.0), 0.5);
}

// L = mean (pred - target)^2
template <typename T>
Var mse(Tape<T>& t, Var pred, Var target) {
  return mean(t, square(t, sub(t, pred, target)));
}

// L = mean [0.5 q^2 + delta (|d| - q)],  q = min(|d|, delta),  d = pred - target
template <typename T>
Var huber(Tape<T>& t, Var pred, Var target, double delta) {
  ORTHORL_CHECK(delta > 0, "huber: delta must be > 0, got " + std::to_string(delta));
  Var a = abs(t, sub(t, pred, target));
  Var q = clamp(t, a, -std::numeric_limits<double>::infinity(), delta);
  Var quadratic = mul_scalar(t, square(t, q), 0.5);
  Var linear = mul_scalar(t, sub(t, a, q), delta);
  return mean(t, add(t, quadratic, linear));
}

// H_i = -sum_j p_ij log p_ij with log p = log_softmax(logits): (N, A) -> (N, 1)
template <typename T>
Var entropy(Tape<T>& t, Var logits) {
  Var logp = log_softmax(t, logits);
  return neg(t, sum(t, mul(t, exp(t, logp), logp), 1));
}

#define ORTHORL_INSTANTIATE(T)                       \
  template Var sigmoid<T>(Tape<T>&, Var);            \
  template Var mse<T>(Tape<T>&, Var, Var);           \
  template Var huber<T>(Tape<T>&, Var, Var, double); \
  template Var entropy<T>(Tape<T>&, Var);
ORTHORL_INSTANTIATE(float)
ORTHORL_INSTANTIATE(double)

}  // namespace orthorl::autograd
