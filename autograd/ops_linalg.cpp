// Matrix product with optional transposes, on Eigen maps over the tensors' storage.
// Shapes: op(a) (N, K), op(b) (K, M), y (N, M).
#include "autograd/ops.hpp"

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
  auto y = n.value.mat();
  const auto xm = x.mat();
  const auto wm = w.mat();
  if (!transpose_a && !transpose_b) y.noalias() = xm * wm;
  if (!transpose_a && transpose_b) y.noalias() = xm * wm.transpose();
  if (transpose_a && !transpose_b) y.noalias() = xm.transpose() * wm;
  if (transpose_a && transpose_b) y.noalias() = xm.transpose() * wm.transpose();
  n.backward = [](Tape<T>& t, Node<T>& n) {
    const bool ta = n.i[0], tb = n.i[1];
    const auto g = n.grad.mat();
    const auto xm = t.value({n.in[0]}).mat();
    const auto wm = t.value({n.in[1]}).mat();
    // da: (dy op(b)^T) for plain a, its transpose (op(b) dy^T) for a^T.
    if (t.requires_grad({n.in[0]})) {
      auto da = t.grad({n.in[0]}).mat();
      if (!ta && !tb) da.noalias() += g * wm.transpose();
      if (!ta && tb) da.noalias() += g * wm;
      if (ta && !tb) da.noalias() += wm * g.transpose();
      if (ta && tb) da.noalias() += wm.transpose() * g.transpose();
    }
    // db: (op(a)^T dy) for plain b, its transpose (dy^T op(a)) for b^T.
    if (t.requires_grad({n.in[1]})) {
      auto db = t.grad({n.in[1]}).mat();
      if (!ta && !tb) db.noalias() += xm.transpose() * g;
      if (!ta && tb) db.noalias() += g.transpose() * xm;
      if (ta && !tb) db.noalias() += xm * g;
      if (ta && tb) db.noalias() += g.transpose() * xm.transpose();
    }
  };
  return Var{t.size() - 1};
}

template Var matmul<float>(Tape<float>&, Var, Var, bool, bool);
template Var matmul<double>(Tape<double>&, Var, Var, bool, bool);

}  // namespace orthorl::autograd
