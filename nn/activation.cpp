#include "nn/activation.hpp"

#include "autograd/ops.hpp"
#include "tensor/error.hpp"

namespace orthorl::nn {

Activation parse_activation(const std::string& name) {
  if (name == "relu") return Activation::kReLU;
  if (name == "tanh") return Activation::kTanh;
  if (name == "identity") return Activation::kIdentity;
  throw InputError("unknown activation '" + name +
                              "'; accepted: relu, tanh, identity");
}

std::string to_string(Activation a) {
  switch (a) {
    case Activation::kReLU: return "relu";
    case Activation::kTanh: return "tanh";
    case Activation::kIdentity: return "identity";
  }
  return "?";
}

template <typename T>
Var activate(Tape<T>& t, Var x, Activation a) {
  switch (a) {
    case Activation::kReLU: return autograd::relu(t, x);
    case Activation::kTanh: return autograd::tanh(t, x);
    case Activation::kIdentity: return x;
  }
  return x;
}

template <typename T>
Var FlattenLayer::forward(Tape<T>& t, Var x) {
  return autograd::flatten(t, x);
}

template Var activate<float>(Tape<float>&, Var, Activation);
template Var activate<double>(Tape<double>&, Var, Activation);
template Var FlattenLayer::forward<float>(Tape<float>&, Var);
template Var FlattenLayer::forward<double>(Tape<double>&, Var);

}  // namespace orthorl::nn
