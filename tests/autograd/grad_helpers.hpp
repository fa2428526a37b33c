// Shared helpers for gradient tests: random float64 inputs and one gradcheck assertion.
#pragma once

#include <doctest/doctest.h>

#include <cmath>
#include <initializer_list>
#include <vector>

#include "autograd/gradcheck.hpp"
#include "tensor/rng.hpp"

namespace orthorl::testing {

// Uniform entries in [lo, hi]; with min_abs > 0, magnitudes are pushed at least that far from 0
// (to keep relu, abs and division away from their kinks).
inline Tensor64 random_tensor(const Shape& s, uint64_t seed, double lo = -1, double hi = 1,
                              double min_abs = 0) {
  Rng r(seed);
  Tensor64 t(s);
  for (int64_t i = 0; i < t.numel(); ++i) {
    double v = r.uniform(lo, hi);
    if (min_abs > 0 && std::abs(v) < min_abs) v = v < 0 ? v - min_abs : v + min_abs;
    t[i] = v;
  }
  return t;
}

// A column vector (n x 1) of the given values.
inline Tensor64 column(std::initializer_list<double> v) {
  return Tensor64::from_values(Shape{int(v.size()), 1}, std::vector<double>(v));
}

// The one tolerance of the gradient tests.
constexpr double kGradTolerance = 1e-6;

// Checks the full Jacobian of f at inputs against central differences, and that it is non-zero.
inline void check_gradient(const autograd::Expression& f, std::vector<Tensor64> inputs) {
  const auto r = autograd::gradcheck(f, std::move(inputs), kGradTolerance);
  INFO(r.str());
  CHECK(r.max_abs_grad > 0);
  CHECK(r.max_error <= kGradTolerance);
}

}  // namespace orthorl::testing
