// Example 1, the tape: y = relu(x W + b) and an MSE loss built op by op, the tape that records
// them, one backward sweep, and every gradient beside its closed form and a gradcheck.
// Shapes: N = 4 rows, I = 3 inputs, O = 2 outputs; x (N, I), W (I, O), b (O), y and t (N, O).
#include <cstdio>

#include "autograd/gradcheck.hpp"
#include "autograd/ops.hpp"
#include "examples/claims.hpp"
#include "tensor/rng.hpp"

using namespace orthorl;
using autograd::Tape;
using autograd::Var;

// The forward pass, one primitive op per node: pre = x W + b, y = relu(pre),
// L = mean((y - t)^2). Returns L; pre and y are handed back for the closed forms.
Var forward(Tape<double>& tape, Var x, Var w, Var b, Var t, Var* pre = nullptr, Var* y = nullptr) {
  const Var p = autograd::add(tape, autograd::matmul(tape, x, w), b);  // (N, O), b broadcast
  const Var out = autograd::relu(tape, p);
  const Var loss = autograd::mean(tape, autograd::square(tape, autograd::sub(tape, out, t)));
  if (pre) *pre = p;
  if (y) *y = out;
  return loss;
}

// Uniform entries in [-1, 1).
Tensor64 random(const Shape& s, Rng& rng) {
  Tensor64 m(s);
  for (int64_t i = 0; i < m.numel(); ++i) m[i] = rng.uniform(-1, 1);
  return m;
}

int main() {
  examples::Claims claims;
  Rng rng(3);
  const Tensor64 x = random({4, 3}, rng), t = random({4, 2}, rng);
  Tensor64 w = random({3, 2}, rng), b = random({2}, rng);
  // Gradient accumulators: backward adds into them, so they start at zero.
  Tensor64 dx({4, 3}), dw({3, 2}), db({2});

  // Forward: each op pushes one node; the leaves point at our tensors and their gradients.
  Tape<double> tape;
  const Var xv = tape.leaf(x, &dx, "x"), wv = tape.leaf(w, &dw, "W"), bv = tape.leaf(b, &db, "b");
  const Var tv = tape.leaf(t, nullptr, "t");  // the target takes no gradient
  Var pre, y;
  const Var loss = forward(tape, xv, wv, bv, tv, &pre, &y);
  std::printf("The tape (creation order is a topological order):\n%s\n", tape.str().c_str());
  std::printf("loss L = %.6f\n\n", tape.value(loss)[0]);

  // Backward: one reverse loop from L, seeded with dL/dL = 1.
  tape.backward(loss);

  // Closed forms, by hand: dL/dy = 2 (y - t) / (N O), dL/dpre = dL/dy [pre > 0],
  // dL/dW = x^T dpre, dL/db = the column sums of dpre, dL/dx = dpre W^T.
  const auto ym = tape.value(y).mat(), pm = tape.value(pre).mat();
  const MatrixRM<double> dy = 2.0 * (ym - t.mat()) / double(t.numel());
  const MatrixRM<double> dpre = dy.cwiseProduct((pm.array() > 0).cast<double>().matrix());
  const auto closed_w = Tensor64::from_matrix(x.mat().transpose() * dpre);
  const auto closed_b = Tensor64::from_matrix(dpre.colwise().sum());
  const auto closed_x = Tensor64::from_matrix(dpre * w.mat().transpose());

  std::printf("relu passes a gradient only where pre > 0:\n");
  examples::print_matrix("pre", tape.value(pre));
  examples::print_matrix("dL/dpre", tape.grad(pre));
  std::printf("\nEach gradient from the tape, then its closed form:\n");
  examples::print_matrix("dW tape", dw);
  examples::print_matrix("x^T dpre", closed_w);
  examples::print_matrix("db tape", db);
  examples::print_matrix("sum dpre", closed_b);
  examples::print_matrix("dx tape", dx);
  examples::print_matrix("dpre W^T", closed_x);
  std::printf("\n");
  claims.at_most("dW = x^T dpre", (dw.mat() - closed_w.mat()).cwiseAbs().maxCoeff(), 1e-15);
  claims.at_most("db = sum_rows dpre", (db.mat() - closed_b.mat()).cwiseAbs().maxCoeff(), 1e-15);
  claims.at_most("dx = dpre W^T", (dx.mat() - closed_x.mat()).cwiseAbs().maxCoeff(), 1e-15);

  // gradcheck: the whole Jacobian of L in (x, W, b) against central differences.
  const auto check = autograd::gradcheck(
      [&](Tape<double>& tp, const std::vector<Var>& in) {
        return forward(tp, in[0], in[1], in[2], tp.leaf(t));
      },
      {x, w, b});
  std::printf("gradcheck: %s\n", check.str().c_str());
  claims.at_most("gradcheck max error", check.max_error, 1e-6);
  claims.at_least("gradcheck max |grad|", check.max_abs_grad, 1e-3);
  return claims.exit_code();
}
