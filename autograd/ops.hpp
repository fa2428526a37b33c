// The differentiable ops. Each op computes its output, pushes one node and, when the output
// requires grad, a backward routine that accumulates (+=) into its inputs' gradients. Forward
// and backward of an op are written together in one function (ops_<family>.cpp).
//
// Shapes: tensors are seen as (rows, cols) matrices, leading extents folded into rows.
// Binary elementwise ops broadcast by the one rule stated at the top of their family below.
// Reductions along an axis keep the reduced axis: axis 0 gives (1,C), axis 1 gives (R,1).
// All ops exist for float (training) and double (gradient checks, theory).
#pragma once

#include <initializer_list>
#include <span>

#include "autograd/tape.hpp"

namespace orthorl::autograd {

// ---- elementwise (ops_elementwise.cpp) ----
// Broadcasting, one rule for every binary elementwise op (add, sub, mul, div, minimum, maximum,
// and the composites built on them, mse and huber), for either operand:
// - NumPy's rule: the shapes are aligned at their last axis, a missing leading axis counts as 1,
//   and on every axis the two extents are equal or one of them is 1, which is then repeated
//   along the other. The result has the larger rank and on every axis the larger extent:
//   (N,C) with (C), (1,C), (N,1), (1) or (1,1) gives (N,C); (N,1) with (1,C) gives (N,C);
//   (B,N,C) with (N,1) gives (B,N,C); (1) with (N,C) gives (N,C).
// - One deliberate difference from NumPy: a rank-1 (N) facing an operand whose last two
//   extents are (N,1) is read as that column (N,1). So (N) with (N,1) gives (N,1), element by
//   element, where NumPy would silently build the (N,N) outer product. Only equal N is read so:
//   (N) with (M,1), M != N, follows NumPy and gives (M,N).
// - Shapes that do not broadcast throw std::invalid_argument naming the op and both shapes.
// Backward sums dy over the axes along which an input was repeated (sum_rep), so each gradient
// has its input's shape.
template <typename T> Var add(Tape<T>& t, Var a, Var b);      // y = a + b
template <typename T> Var sub(Tape<T>& t, Var a, Var b);      // y = a - b
template <typename T> Var mul(Tape<T>& t, Var a, Var b);      // y = a b
template <typename T> Var div(Tape<T>& t, Var a, Var b);      // y = a / b
template <typename T> Var minimum(Tape<T>& t, Var a, Var b);  // y = min(a, b), dy to a on ties
template <typename T> Var maximum(Tape<T>& t, Var a, Var b);  // y = max(a, b), dy to a on ties
template <typename T> Var neg(Tape<T>& t, Var x);                   // y = -x
template <typename T> Var add_scalar(Tape<T>& t, Var x, double c);  // y = x + c
template <typename T> Var mul_scalar(Tape<T>& t, Var x, double c);  // y = c x
template <typename T> Var relu(Tape<T>& t, Var x);                  // y = max(x, 0)
template <typename T> Var tanh(Tape<T>& t, Var x);                  // y = tanh(x)
template <typename T> Var exp(Tape<T>& t, Var x);                   // y = e^x
template <typename T> Var log(Tape<T>& t, Var x);                   // y = ln x
template <typename T> Var square(Tape<T>& t, Var x);                // y = x^2
template <typename T> Var sqrt(Tape<T>& t, Var x);                  // y = sqrt(x)
template <typename T> Var abs(Tape<T>& t, Var x);                   // y = |x|
// y = min(max(x, lo), hi); dy/dx = [lo <= x <= hi], bounds included (torch.clamp's backward).
template <typename T> Var clamp(Tape<T>& t, Var x, double lo, double hi);

// ---- reductions and normalisers (ops_reduce.cpp) ----
template <typename T> Var sum(Tape<T>& t, Var x);                   // y = sum_ij x_ij, (1)
template <typename T> Var mean(Tape<T>& t, Var x);                  // y = sum_ij x_ij / n, (1)
template <typename T> Var sum(Tape<T>& t, Var x, int axis);         // keepdims sum
template <typename T> Var mean(Tape<T>& t, Var x, int axis);        // keepdims mean
template <typename T> Var max(Tape<T>& t, Var x, int axis);  // keepdims max; argmax: t.indices(y)
template <typename T> Var softmax(Tape<T>& t, Var x);        // y_ij = e^x_ij / sum_j e^x_ij
template <typename T> Var log_softmax(Tape<T>& t, Var x);    // y_ij = x_ij - log sum_j e^x_ij

// ---- linear algebra (ops_linalg.cpp) ----
// y = op(a) op(b), op(m) = m or m^T: (N,K) x (K,M) -> (N,M).
template <typename T>
Var matmul(Tape<T>& t, Var a, Var b, bool transpose_a = false, bool transpose_b = false);
// y = x w + b, or relu(x w + b): x (N,I), w (I,O), b (O) -> (N,O). Fused: one node, one pass.
// x may also be (N, d1, ..., dk) with d1 ... dk = I, read row by row as flatten(x) without a copy.
template <typename T> Var linear(Tape<T>& t, Var x, Var w, Var b, bool relu = false);

// ---- shape (ops_shape.cpp) ----
template <typename T> Var reshape(Tape<T>& t, Var x, const Shape& s);  // same elements
template <typename T> Var flatten(Tape<T>& t, Var x);                  // (N, ...) -> (N, rest)
// y = x with its axes reordered: y.dim(k) = x.dim(axes[k]), rank <= 4; every axis once.
// permute(t, x, {0, 3, 1, 2}): (N, H, W, C) -> (N, C, H, W), the layout conv2d takes.
template <typename T> Var permute(Tape<T>& t, Var x, std::initializer_list<int> axes);
template <typename T> Var concat(Tape<T>& t, Var a, Var b);            // (N,A),(N,B) -> (N,A+B)
template <typename T> Var slice_rows(Tape<T>& t, Var x, int begin, int end);  // rows [b, e)
template <typename T> Var gather(Tape<T>& t, Var x, std::span<const int> cols);  // y_i = x_i,c_i
template <typename T> Var stop_gradient(Tape<T>& t, Var x);  // y = x, dy/dx = 0

// ---- normalisation and convolution (ops_norm.cpp, ops_conv.cpp) ----
// y = (x - mean_row) / sqrt(var_row + eps) * gamma + beta, per row of (N, F); gamma, beta (F).
template <typename T> Var layer_norm(Tape<T>& t, Var x, Var gamma, Var beta, double eps = 1e-5);
// x (N,C,H,W), w (O,C,KH,KW), bias (O) -> (N,O,H',W'); H' = (H + 2 pad - KH) / stride + 1.
// With relu, y = relu(conv) in one node, as linear's.
template <typename T>
Var conv2d(Tape<T>& t, Var x, Var w, Var bias, int stride = 1, int padding = 0, bool relu = false);

// ---- composites of the primitives above (ops_composite.cpp) ----
template <typename T> Var sigmoid(Tape<T>& t, Var x);           // y = 1 / (1 + e^-x)
template <typename T> Var mse(Tape<T>& t, Var pred, Var target);  // mean (pred - target)^2
// mean of 0.5 d^2 for |d| <= delta, delta (|d| - 0.5 delta) beyond; d = pred - target.
template <typename T> Var huber(Tape<T>& t, Var pred, Var target, double delta = 1.0);
template <typename T> Var entropy(Tape<T>& t, Var logits);  // per row -sum_j p_j log p_j, (N,1)

// ---- distributions (ops_distribution.cpp) ----
// The diagonal Gaussian N(mean, diag(e^{2 log_std})) of a continuous policy, fused: one node
// each. mean (M,A); log_std (1,A) or (A), shared by every row; x (M,A) a constant (the sample).
// y_i = sum_j -0.5 u_ij^2 - log_std_j - 0.5 log 2 pi, u_ij = (x_ij - mean_ij) e^{-log_std_j}; (M,1)
template <typename T>
Var gaussian_log_prob(Tape<T>& t, Var mean, Var log_std, const TensorT<T>& x);
// y = sum_j log_std_j + 0.5 A (1 + log 2 pi), the entropy of every row; (1)
template <typename T> Var gaussian_entropy(Tape<T>& t, Var log_std);

}  // namespace orthorl::autograd
