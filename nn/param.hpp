// Param: a named tensor that persists across steps, with its gradient accumulator.
// A parameter that is not trainable (a fixed projection) enters the tape without a gradient,
// so backward never touches it and optimizers keep no state for it.
#pragma once

#include <string>

#include "autograd/tape.hpp"

namespace orthorl::nn {

using autograd::Tape;
using autograd::Var;

template <typename T>
struct ParamT {
  std::string name;
  TensorT<T> value;
  TensorT<T> grad;  // same shape as value; the caller zeroes it before a backward pass
  bool trainable = true;

  ParamT() = default;
  ParamT(std::string n, const Shape& s, bool train = true)
      : name(std::move(n)), value(s), grad(s), trainable(train) {}

  // This parameter as a leaf of the tape.
  Var use(Tape<T>& t) { return t.leaf(value, trainable ? &grad : nullptr, name.c_str()); }
  void zero_grad() { grad.zero(); }
};

using Param = ParamT<float>;

// Joins a module prefix and a member name: "encoder.0" + "weight" -> "encoder.0.weight".
inline std::string join_name(const std::string& prefix, const std::string& name) {
  return prefix.empty() ? name : prefix + "." + name;
}

}  // namespace orthorl::nn
