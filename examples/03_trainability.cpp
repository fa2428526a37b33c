// Example 3, the trainability proposition, live. Gradient descent on (theta, W) behind a fixed
// orthonormal B, side by side with gradient descent on the direct (theta, C) started from
// C_0 = A_0: the two move A_t and C_t identically. With a Gaussian B they separate, and each
// step of A is the direct step preconditioned by B^T B. The trainings are theory/'s
// (theory/twin_training.hpp), the ones `orthorl theory` checks.
// Row convention (theory/bottleneck_net.hpp): A = W B, (D, k); the paper's A = B^T W.
#include <algorithm>
#include <cstdio>
#include <vector>

#include "examples/claims.hpp"
#include "tensor/linalg.hpp"
#include "theory/equivalence.hpp"
#include "theory/gaussian_basis.hpp"

using namespace orthorl;

double max_of(const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); }

// Trains the twins and prints where they stand at a few steps.
theory::TwinTrace run(theory::TwinConfig cfg) {
  cfg.one_step = true;
  const theory::TwinTrace tr = theory::train_twins<double>(cfg);
  // The eigenvalues of B^T B are the squared singular values of B.
  const linalg::Vec<double> spectrum =
      linalg::singular_values<double>(tr.basis.mat()).array().square();
  std::printf("B %s, D = %d, k = %d, lr = %g, %d steps; eigenvalues of B^T B: %.3f .. %.3f\n",
              nn::to_string(cfg.mode).c_str(), cfg.d, cfg.k, cfg.lr, cfg.steps, spectrum.minCoeff(),
              spectrum.maxCoeff());
  // one-step err: |A_{t+1} - (A_t - lr G_t B^T B)|, G_t = dL/dC of the direct net at C = A_t.
  std::printf("%6s %12s %12s %12s %14s\n", "step", "loss", "|A_t - C_t|", "|A_t|", "one-step err");
  for (int t : {0, 1, 2, 5, 10, 20, 50, 100, 200, 299})
    std::printf("%6d %12.4e %12.3e %12.4f %14.3e\n", t, tr.loss[t], tr.a_gap[t], tr.a_norm[t],
                tr.one_step[t]);
  return tr;
}

int main() {
  examples::Claims claims;

  // Orthonormal B: A_t and C_t stay equal to rounding over every step.
  theory::TwinConfig ortho = theory::equivalence_defaults();
  ortho.steps = 300;
  std::printf("1. (theta, W) behind an orthonormal B vs (theta, C), C_0 = A_0 = W_0 B\n");
  const theory::TwinTrace o = run(ortho);
  claims.at_most("orthonormal B: max_t |A_t - C_t|", max_of(o.a_gap), 1e-9);
  claims.at_most("orthonormal B: max_t |theta_t - theta'_t|", max_of(o.theta_gap), 1e-9);
  claims.at_most("orthonormal B: the loss fell to a tenth", o.loss.back() / o.loss.front(), 0.1);

  // Gaussian B, the same step size: the gap grows, and every step of A is
  // A_{t+1} = A_t - lr G_t (B^T B), G_t the direct network's gradient at A_t.
  theory::TwinConfig gauss = theory::gaussian_defaults();
  gauss.lr = ortho.lr;
  gauss.steps = ortho.steps;
  std::printf("\n2. the same with a Gaussian B (i.i.d. N(0, 1), not orthonormal)\n");
  const theory::TwinTrace g = run(gauss);
  claims.at_least("Gaussian B: |A_T - C_T|", g.a_gap.back(), 0.1);
  claims.at_least("Gaussian B: the gap grows, |A_20 - C_20| / |A_1 - C_1|",
                  g.a_gap[20] / g.a_gap[1], 5);
  claims.at_most("Gaussian B: each step is the B^T B-preconditioned step", max_of(g.one_step),
                 1e-9);
  claims.at_most("orthonormal B: the same identity with B^T B = I", max_of(o.one_step), 1e-9);
  return claims.exit_code();
}
