// gradcheck: the reverse-mode Jacobian of an expression against central finite differences,
// in float64, over every (output, input) element pair.
//
// error(i, j) = |J_ad - J_fd| / max(1, |J_ad|, |J_fd|)   (relative, absolute near zero)
// with J_fd = (f(x + h e_j) - f(x - h e_j)) / (2 h), h = 1e-6 by default.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "autograd/tape.hpp"

namespace orthorl::autograd {

struct GradcheckResult {
  double max_error = 0;        // the largest error(i, j) above
  double max_abs_grad = 0;     // the largest |J_ad| entry: a non-zero gradient was checked
  int worst_input = -1;        // where the largest error is: input, element, output element
  int64_t worst_element = -1;
  int64_t worst_output = -1;
  double analytic = 0, numeric = 0;  // the two Jacobian entries there
  bool ok = false;              // max_error <= tolerance and max_abs_grad > 0
  std::string str() const;
};

// f builds the expression from one leaf per input and returns its output Var.
using Expression = std::function<Var(Tape<double>&, const std::vector<Var>&)>;

GradcheckResult gradcheck(const Expression& f, std::vector<Tensor64> inputs,
                          double tolerance = 1e-6, double h = 1e-6);

}  // namespace orthorl::autograd
