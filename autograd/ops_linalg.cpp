// Matrix product with optional transposes, on Eigen maps over the tensors' storage.
// Shapes: op(a) (N, K), op(b) (K, M), y (N, M).
#include "autograd/ops.hpp"
#include "tensor/gemm.hpp"

namespace orthorl::autograd {

// y = op(a) op(b);  d op(a) += dy op(b)^T,  d op(b) += op(a)^T dy
template <typename T>
Var matmul(Tape<T>& t, Var a, Var b, bool transpose_a, bool transpose_b) {
  const TensorT<T>& x = t.value(a);
  const TensorT<T>& w = t.value(b);
  ORTHORL_CHECK(x.rank() == 2 && w.rank() == 2, "matmul: " + x.shape().str() + " x " +
                                                    w.shape().str() + ": both must be rank 2");
  const int n_rows = transpose_a ? x.dim(1) : x.dim(0), k_a = transpose_a ? x.dim(0) : x.dim(1);
  const int k_b = transpose_b ? w.dim(1) : w.dim(0), m_cols = transpose_b ? w.dim(0) : w.dim(1);
  ORTHORL_CHECK(k_a == k_b, std::string("matmul: ") + x.shape().str() + (transpose_a ? "^T" : "") +
                                " x " + w.shape().str() + (transpose_b ? "^T" : "") +
                                ": inner dimensions differ (" + std::to_string(k_a) + " vs " +
                                std::to_string(k_b) + ")");
  Node<T>& n = t.push("matmul", {a, b});
  n.i[0] = transpose_a;
  n.i[1] = transpose_b;
  n.value.resize(Shape{n_rows, m_cols});
  gemm<T>(x.mat(), transpose_a, w.mat(), transpose_b, n.value.mat(), false);
  n.backward = [](Tape<T>& t, Node<T>& n) {
    const bool ta = n.i[0], tb = n.i[1];
    const TensorT<T>& g = n.grad;
    const TensorT<T>& xv = t.value({n.in[0]});
    const TensorT<T>& wv = t.value({n.in[1]});
    // da: (dy op(b)^T) for plain a, its transpose (op(b) dy^T) for a^T.
    // Each adds into its gradient, or writes it when nothing has reached it yet.
    bool write = false;
    if (t.requires_grad({n.in[0]})) {
      auto da = t.grad_to_write({n.in[0]}, write).mat();
      if (!ta) gemm<T>(g.mat(), false, wv.mat(), !tb, da, !write);
      if (ta) gemm<T>(wv.mat(), tb, g.mat(), true, da, !write);
    }
    // db: (op(a)^T dy) for plain b, its transpose (dy^T op(a)) for b^T.
    if (t.requires_grad({n.in[1]})) {
      auto db = t.grad_to_write({n.in[1]}, write).mat();
      if (!tb) gemm<T>(xv.mat(), !ta, g.mat(), false, db, !write);
      if (tb) gemm<T>(g.mat(), true, xv.mat(), ta, db, !write);
    }
  };
  return Var{t.size() - 1};
}

// y = x w + b, or relu(x w + b): one node, the bias and the clamp applied while the product is
// still in registers. The backward masks dy where relu clamped (dy', kept in n.scratch), sums
// db += columns of dy', then dx += dy' w^T, dw += x^T dy'. Tests compare it with matmul,
// add and relu composed.
template <typename T>
Var linear(Tape<T>& t, Var x, Var w, Var b, bool relu) {
  const TensorT<T>& xv = t.value(x);
  const TensorT<T>& wv = t.value(w);
  const TensorT<T>& bv = t.value(b);
  ORTHORL_CHECK(xv.rank() >= 2 && wv.rank() == 2 && xv.numel() == int64_t(xv.dim(0)) * wv.dim(0) &&
                    bv.numel() == wv.dim(1),
                "linear: x " + xv.shape().str() + ", w " + wv.shape().str() + ", b " +
                    bv.shape().str() +
                    "; accepted: x (N,I) or (N,...) of I per row, w (I,O), b (O)");
  Node<T>& n = t.push(relu ? "linear_relu" : "linear", {x, w, b});
  n.i[0] = relu;
  n.value.resize(Shape{xv.dim(0), wv.dim(1)});
  gemm<T>(cmap(xv.data(), xv.dim(0), wv.dim(0)), false, wv.mat(), false, n.value.mat(), false,
          GemmEpilogue<T>{bv.data(), relu});
  n.backward = [](Tape<T>& t, Node<T>& n) {
    const int rows = n.value.rows(), cols = n.value.cols();
    const bool relu = n.i[0];
    const T* y = n.value.data();
    const T* g = n.grad.data();
    // dy' = dy where y > 0 (relu) or dy itself; then db += column sums of dy', row by row (a
    // loop without branches, vectorised along the columns).
    if (relu) {
      n.scratch.resize(n.value.shape());
      T* gm = n.scratch.data();
      for (int64_t e = 0; e < n.value.numel(); ++e) gm[e] = y[e] > T(0) ? g[e] : T(0);
      g = gm;
    }
    if (t.requires_grad({n.in[2]})) {
      T* db = t.grad({n.in[2]}).data();
      for (int r = 0; r < rows; ++r)
        for (int c = 0; c < cols; ++c) db[c] += g[int64_t(r) * cols + c];
    }
    // dx and dw are added, or written when nothing has reached them yet.
    const Eigen::Map<const MatrixRM<T>> gmat(g, rows, cols);
    bool write = false;
    const int in = t.value({n.in[1]}).dim(0);
    if (t.requires_grad({n.in[0]})) {
      Eigen::Map<MatrixRM<T>> dx(t.grad_to_write({n.in[0]}, write).data(), rows, in);
      gemm<T>(gmat, false, t.value({n.in[1]}).mat(), true, dx, !write);
    }
    if (t.requires_grad({n.in[1]})) {
      auto dw = t.grad_to_write({n.in[1]}, write).mat();
      gemm<T>(cmap(t.value({n.in[0]}).data(), rows, in), true, gmat, false, dw, !write);
    }
  };
  return Var{t.size() - 1};
}

template Var matmul<float>(Tape<float>&, Var, Var, bool, bool);
template Var matmul<double>(Tape<double>&, Var, Var, bool, bool);
template Var linear<float>(Tape<float>&, Var, Var, Var, bool);
template Var linear<double>(Tape<double>&, Var, Var, Var, bool);

}  // namespace orthorl::autograd
