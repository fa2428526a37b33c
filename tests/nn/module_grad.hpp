// Gradient check for a whole module in float64: the loss sum(R * module(x)) with a fixed random
// R, analytic gradients of every trainable parameter and of x against central differences.
#pragma once

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>

#include "../autograd/grad_helpers.hpp"
#include "autograd/ops.hpp"
#include "nn/param.hpp"

namespace orthorl::testing {

template <typename Module>
void check_module_gradient(Module& m, Tensor64 x) {
  using namespace autograd;
  Tape<double> t;
  Tensor64 dx(x.shape()), r;
  auto loss = [&]() {
    t.clear();
    Var y = m.forward(t, t.leaf(x, &dx));
    if (r.numel() == 0) r = random_tensor(t.value(y).shape(), 99);
    return sum(t, mul(t, y, t.leaf(r)));
  };
  // Analytic.
  m.for_each_param("", [](const std::string&, nn::ParamT<double>& p) { p.grad.zero(); });
  dx.zero();
  t.backward(loss());
  double worst = 0, biggest = 0;
  auto compare = [&](Tensor64& value, const Tensor64& grad) {
    for (int64_t i = 0; i < value.numel(); ++i) {
      const double v = value[i], h = 1e-6;
      value[i] = v + h;
      const double up = t.value(loss())[0];
      value[i] = v - h;
      const double down = t.value(loss())[0];
      value[i] = v;
      const double num = (up - down) / (2 * h), an = grad[i];
      worst = std::max(worst, std::abs(an - num) / std::max({1.0, std::abs(an), std::abs(num)}));
      biggest = std::max(biggest, std::abs(an));
    }
  };
  const Tensor64 dx_copy = dx;
  compare(x, dx_copy);
  m.for_each_param("", [&](const std::string& name, nn::ParamT<double>& p) {
    if (!p.trainable) return;
    CAPTURE(name);
    const Tensor64 g = p.grad;
    compare(p.value, g);
  });
  CHECK(biggest > 0);
  CHECK(worst <= kGradTolerance);
}

}  // namespace orthorl::testing
