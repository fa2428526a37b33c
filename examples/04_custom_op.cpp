// Example 4, write your own op: softplus(x) = log(1 + e^x), defined here, outside the library,
// with the same public API the library's own ops use (autograd/tape.hpp): push a node, fill its
// value, set its backward. Then gradcheck it and train a tiny network with it.
// Shapes: x (N, 1) inputs, hidden (N, P), y (N, 1); N = 64 points, P = 16 hidden units.
#include <cmath>
#include <cstdio>

#include "autograd/gradcheck.hpp"
#include "autograd/ops.hpp"
#include "examples/claims.hpp"
#include "nn/linear.hpp"
#include "nn/optim.hpp"

using namespace orthorl;
using autograd::Node;
using autograd::Tape;
using autograd::Var;

// y = softplus(x) = log(1 + e^x);  dx += dy sigmoid(x), sigmoid(x) = 1 / (1 + e^-x).
// Forward as max(x, 0) + log1p(e^-|x|), which cannot overflow for large |x|.
template <typename T>
Var softplus(Tape<T>& t, Var x) {
  // Forward: a node with input x (it requires grad if x does), and its value.
  Node<T>& n = t.push("softplus", {x});
  const auto xs = t.value(x).array();
  n.value.resize(t.value(x).shape());
  n.value.array() = xs.max(T(0)) + (-xs.abs()).exp().log1p();
  // Backward: n.grad is dL/dy; add dL/dx into the input's gradient.
  n.backward = [](Tape<T>& t, Node<T>& n) {
    const auto xs = t.value({n.in[0]}).array();
    t.grad({n.in[0]}).array() += n.grad.array() / (T(1) + (-xs).exp());
  };
  return Var{t.size() - 1};
}

int main() {
  examples::Claims claims;
  Rng rng(5);

  // The op's value beside the same function composed from library ops, log(1 + e^x).
  Tensor64 x({2, 3});
  for (int64_t i = 0; i < x.numel(); ++i) x[i] = rng.uniform(-4, 4);
  Tape<double> tape;
  const Var xv = tape.leaf(x);
  const Var ours = softplus(tape, xv);
  const Var composed = autograd::log(tape, autograd::add_scalar(tape, autograd::exp(tape, xv), 1));
  examples::print_matrix("x", x);
  examples::print_matrix("softplus", tape.value(ours));
  examples::print_matrix("log(1+e^x)", tape.value(composed));
  claims.at_most("softplus = log(1 + e^x)",
                 (tape.value(ours).mat() - tape.value(composed).mat()).cwiseAbs().maxCoeff(),
                 1e-14);
  std::printf("softplus(1000) = %.1f (the composed form overflows: e^1000 = inf)\n", [] {
    Tensor64 big({1});
    big[0] = 1000;
    Tape<double> t;
    return t.value(softplus(t, t.leaf(big)))[0];
  }());

  // gradcheck: the backward above against central differences.
  const auto check = autograd::gradcheck(
      [](Tape<double>& t, const std::vector<Var>& in) { return softplus(t, in[0]); }, {x});
  std::printf("gradcheck: %s\n", check.str().c_str());
  claims.at_most("softplus gradcheck max error", check.max_error, 1e-6);
  claims.at_least("softplus gradcheck max |grad|", check.max_abs_grad, 0.5);

  // A tiny network that uses it: y = Linear(softplus(Linear(x))), fitted to sin(2x) by Adam.
  Tensor xs({64, 1}), ys({64, 1});
  for (int i = 0; i < 64; ++i) {
    xs[i] = -2.f + 4.f * float(i) / 63.f;
    ys[i] = std::sin(2.f * xs[i]);
  }
  nn::Linear l1(1, 16, nn::Init::kXavierUniform, rng), l2(16, 1, nn::Init::kXavierUniform, rng);
  std::vector<nn::Param*> params = nn::parameters<float>(l1);
  for (nn::Param* p : nn::parameters<float>(l2)) params.push_back(p);
  nn::Adam adam(params, nn::AdamConfig{2e-3});
  Tape<float> t;
  double first = 0, last = 0;
  std::printf("\nfitting sin(2x) on [-2, 2] with Linear(1,16) softplus Linear(16,1), Adam 2e-3:\n");
  for (int step = 0; step <= 2000; ++step) {
    t.clear();
    const Var pred = l2.forward(t, softplus(t, l1.forward(t, t.leaf(xs))));
    const Var loss = autograd::mse(t, pred, t.leaf(ys));
    last = t.value(loss)[0];
    if (step == 0) first = last;
    if (step % 400 == 0) std::printf("  step %4d  loss %.5f\n", step, last);
    nn::zero_grad(params);
    t.backward(loss);
    adam.step();
  }
  claims.at_most("the network learned: final loss / first loss", last / first, 0.05);
  return claims.exit_code();
}
