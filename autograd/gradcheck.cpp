#include "autograd/gradcheck.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace orthorl::autograd {

std::string GradcheckResult::str() const {
  std::ostringstream os;
  os << "max error " << max_error << " at input " << worst_input << " element " << worst_element
     << " output " << worst_output << " (analytic " << analytic << ", numeric " << numeric
     << "), max |grad| " << max_abs_grad << (ok ? ": ok" : ": FAILED");
  return os.str();
}

GradcheckResult gradcheck(const Expression& f, std::vector<Tensor64> inputs, double tolerance,
                          double h) {
  const int n_in = int(inputs.size());
  std::vector<Tensor64> grads(n_in);
  Tape<double> tape;

  // Evaluate f on the current inputs; returns a copy of the output.
  auto evaluate = [&]() {
    tape.clear();
    std::vector<Var> vars;
    for (int k = 0; k < n_in; ++k) vars.push_back(tape.leaf(inputs[k], &grads[k]));
    return Tensor64(tape.value(f(tape, vars)));
  };

  // Analytic Jacobian, one reverse sweep per output element: jac[k](o, j).
  const Tensor64 y0 = evaluate();
  const int64_t n_out = y0.numel();
  std::vector<MatrixRM<double>> jac(n_in);
  for (int k = 0; k < n_in; ++k) jac[k].setZero(n_out, inputs[k].numel());
  for (int64_t o = 0; o < n_out; ++o) {
    tape.clear();
    std::vector<Var> vars;
    for (int k = 0; k < n_in; ++k) {
      grads[k] = Tensor64(inputs[k].shape());
      vars.push_back(tape.leaf(inputs[k], &grads[k]));
    }
    Var y = f(tape, vars);
    Tensor64 seed(tape.value(y).shape());
    seed[o] = 1.0;
    tape.backward(y, seed);
    for (int k = 0; k < n_in; ++k) jac[k].row(o) = grads[k].array().matrix().transpose();
  }

  // Central differences, one input element at a time.
  GradcheckResult r;
  for (int k = 0; k < n_in; ++k) {
    for (int64_t j = 0; j < inputs[k].numel(); ++j) {
      const double x = inputs[k][j];
      inputs[k][j] = x + h;
      const Tensor64 yp = evaluate();
      inputs[k][j] = x - h;
      const Tensor64 ym = evaluate();
      inputs[k][j] = x;
      for (int64_t o = 0; o < n_out; ++o) {
        const double numeric = (yp[o] - ym[o]) / (2 * h);
        const double analytic = jac[k](o, j);
        const double err =
            std::abs(analytic - numeric) / std::max({1.0, std::abs(analytic), std::abs(numeric)});
        r.max_abs_grad = std::max(r.max_abs_grad, std::abs(analytic));
        if (err > r.max_error || r.worst_input < 0) {
          r.max_error = std::max(err, r.max_error);
          if (err >= r.max_error) {
            r.worst_input = k;
            r.worst_element = j;
            r.worst_output = o;
            r.analytic = analytic;
            r.numeric = numeric;
          }
        }
      }
    }
  }
  r.ok = r.max_error <= tolerance && r.max_abs_grad > 0;
  return r;
}

}  // namespace orthorl::autograd
