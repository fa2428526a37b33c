// Activation functions as parameter-free layers.
#pragma once

#include <string>

#include "nn/param.hpp"

namespace orthorl::nn {

enum class Activation { kReLU, kTanh, kIdentity };

Activation parse_activation(const std::string& name);  // "relu", "tanh", "identity"
std::string to_string(Activation a);

// y = act(x)
template <typename T>
Var activate(Tape<T>& t, Var x, Activation a);

// A layer wrapper, for Sequential.
struct ActivationLayer {
  Activation kind = Activation::kReLU;
  template <typename T>
  Var forward(Tape<T>& t, Var x) {
    return activate(t, x, kind);
  }
  template <typename F>
  void for_each_param(const std::string&, F&&) {}
};

// (N, ...) -> (N, rest), for Sequential.
struct FlattenLayer {
  template <typename T>
  Var forward(Tape<T>& t, Var x);
  template <typename F>
  void for_each_param(const std::string&, F&&) {}
};

}  // namespace orthorl::nn
