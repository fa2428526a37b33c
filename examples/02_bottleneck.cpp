// Example 2, through the bottleneck: phi -> Linear (W, b) -> z -> fixed B -> h -> Linear head
// -> MSE. One gradient followed from the loss back through B^T to W, in mode fixed, then
// trainable. With --dot FILE it also writes the tape as Graphviz dot (tools/render_tape.sh).
// Shapes: N = 5 states, D = 6 features, k = 2 bottleneck, m = 3 outputs.
//   phi (N, D), W (D, D), z = phi W + b (N, D), B (D, k), h = z B (N, k), y (N, m).
// Row convention: h = phi A + a with A = W B (D, k), the paper's A = B^T W transposed, so the
// proof's dL/dW = B dL/dA reads dL/dW = (dL/dA) B^T here.
#include <cstdio>
#include <cstring>
#include <fstream>

#include "autograd/ops.hpp"
#include "examples/claims.hpp"
#include "nn/linear.hpp"
#include "nn/optim.hpp"
#include "nn/ortho_projection.hpp"
#include "tensor/linalg.hpp"

using namespace orthorl;
using nn::ProjectionMode;

struct Net {
  nn::LinearT<double> encoder;              // W, b
  nn::OrthoProjectionT<double> projection;  // B
  nn::LinearT<double> head;                 // theta
};

// The vars of one forward pass that the gradients are read from.
struct Pass {
  autograd::Var z, h, loss;
};

Pass forward(autograd::Tape<double>& t, Net& net, const Tensor64& phi, const Tensor64& y) {
  Pass p;
  p.z = net.encoder.forward(t, t.leaf(phi, nullptr, "phi"));
  p.h = net.projection.forward(t, p.z);
  p.loss = autograd::mse(t, net.head.forward(t, p.h), t.leaf(y, nullptr, "y"));
  return p;
}

double max_abs(const MatrixRM<double>& m) { return m.cwiseAbs().maxCoeff(); }

int main(int argc, char** argv) {
  examples::Claims claims;
  Rng rng(11);
  Tensor64 phi({5, 6}), y({5, 3});
  for (int64_t i = 0; i < phi.numel(); ++i) phi[i] = rng.normal();
  for (int64_t i = 0; i < y.numel(); ++i) y[i] = rng.normal();
  Net net{nn::LinearT<double>(6, 6, nn::Init::kLecunNormal, rng),
          nn::OrthoProjectionT<double>(6, 2, ProjectionMode::kFixed, nn::ProjectionInit::kQr, rng),
          nn::LinearT<double>(2, 3, nn::Init::kLecunNormal, rng)};
  const Tensor64& b = net.projection.basis.value;  // B (D, k), B^T B = I
  // The names the tape prints for the parameters' leaves.
  net.encoder.weight.name = "W";
  net.encoder.bias.name = "b";
  net.head.weight.name = "head.W";
  net.head.bias.name = "head.b";

  // Mode fixed: B enters the tape as a leaf without a gradient ("grad no" below).
  autograd::Tape<double> tape;
  const Pass p = forward(tape, net, phi, y);
  std::printf("The tape, mode fixed:\n%s\n", tape.str().c_str());
  if (argc == 3 && std::strcmp(argv[1], "--dot") == 0) std::ofstream(argv[2]) << tape.dot();
  tape.backward(p.loss);

  // The gradient arriving at h, then the step through the projection: dz = dh B^T.
  const Tensor64& dh = tape.grad(p.h);
  const Tensor64& dz = tape.grad(p.z);
  const auto dh_bt = Tensor64::from_matrix(dh.mat() * b.mat().transpose());
  std::printf("dh = dL/dh arrives from the head, (N, k):\n");
  examples::print_matrix("dh", dh);
  std::printf("dz = dL/dz, from the tape and as dh B^T, (N, D):\n");
  examples::print_matrix("dz tape", dz);
  examples::print_matrix("dh B^T", dh_bt);
  claims.at_most("dz = dh B^T", max_abs(dz.mat() - dh_bt.mat()), 1e-15);

  // dW = phi^T dz, and the proof's form: dL/dA = phi^T dh (A = W B), dL/dW = (dL/dA) B^T.
  const Tensor64& dw = net.encoder.weight.grad;
  const MatrixRM<double> da = phi.mat().transpose() * dh.mat();
  const auto proof = Tensor64::from_matrix(da * b.mat().transpose());
  std::printf("dW, from the tape and as the proof's (dL/dA) B^T, (D, D), first two rows:\n");
  examples::print_matrix("dW tape", Tensor64::from_matrix(dw.mat().topRows(2)));
  examples::print_matrix("dL/dA B^T", Tensor64::from_matrix(proof.mat().topRows(2)));
  claims.at_most("dW = phi^T dz", max_abs(dw.mat() - phi.mat().transpose() * dz.mat()), 1e-14);
  claims.at_most("dW = (dL/dA) B^T", max_abs(dw.mat() - proof.mat()), 1e-14);
  // So dW lies in the k columns of B: its rank is k, not D.
  const linalg::Vec<double> sv = linalg::singular_values<double>(dw.mat());
  std::printf("singular values of dW:");
  for (int i = 0; i < sv.size(); ++i) std::printf(" %.2e", sv[i]);
  std::printf("\n");
  claims.at_most("dW has rank k: singular value k+1", sv[net.projection.k], 1e-14);
  claims.at_most("B receives nothing in mode fixed: |dB|", max_abs(net.projection.basis.grad.mat()),
                 0);

  // Mode trainable, the same B: now B is a leaf with a gradient, dB = z^T dh.
  Net tr{net.encoder, nn::OrthoProjectionT<double>(b, ProjectionMode::kTrainable), net.head};
  nn::zero_grad(nn::parameters<double>(tr.encoder));
  nn::zero_grad(nn::parameters<double>(tr.head));
  tape.clear();
  const Pass q = forward(tape, tr, phi, y);
  tape.backward(q.loss);
  const Tensor64& db = tr.projection.basis.grad;
  const MatrixRM<double> closed_db = tape.value(q.z).mat().transpose() * tape.grad(q.h).mat();
  std::printf("\nMode trainable, dB = z^T dh, (D, k):\n");
  examples::print_matrix("dB tape", db);
  claims.at_most("dB = z^T dh", max_abs(db.mat() - closed_db), 1e-14);
  claims.at_most("dW is the same in both modes", max_abs(tr.encoder.weight.grad.mat() - dw.mat()),
                 0);
  // One SGD step moves B off the orthonormal matrices: nothing puts it back.
  nn::SgdT<double> sgd({&tr.projection.basis}, 0.1);
  sgd.step();
  std::printf("after one SGD step (lr 0.1) on B: max |B^T B - I| = %.3e\n",
              tr.projection.orthonormality_error());
  claims.at_least("a trained B leaves B^T B = I", tr.projection.orthonormality_error(), 1e-4);
  return claims.exit_code();
}
