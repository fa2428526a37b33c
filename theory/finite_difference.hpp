// Central finite differences of a scalar loss with respect to every entry of a tensor, held
// against an analytic gradient with autograd::gradcheck's error measure:
//   error_j = |g_j - fd_j| / max(1, |g_j|, |fd_j|),  fd_j = (L(x + h e_j) - L(x - h e_j)) / (2 h).
#pragma once

#include <algorithm>
#include <cmath>

#include "tensor/tensor.hpp"

namespace orthorl::theory {

struct FdResult {
  double max_error = 0;     // the largest error_j
  double max_abs_grad = 0;  // the largest |g_j|: the comparison was not made against zeros
};

// loss() re-evaluates the loss at the current contents of x; x is restored afterwards.
template <typename Loss>
FdResult finite_difference(Tensor64& x, const Tensor64& grad, Loss&& loss, double h = 1e-6) {
  FdResult r;
  for (int64_t j = 0; j < x.numel(); ++j) {
    const double keep = x[j];
    x[j] = keep + h;
    const double up = loss();
    x[j] = keep - h;
    const double down = loss();
    x[j] = keep;
    const double fd = (up - down) / (2 * h), g = grad[j];
    r.max_error =
        std::max(r.max_error, std::abs(g - fd) / std::max({1.0, std::abs(g), std::abs(fd)}));
    r.max_abs_grad = std::max(r.max_abs_grad, std::abs(g));
  }
  return r;
}

}  // namespace orthorl::theory
