// Layer normalisation over the last axis, fused (one pass forward, one backward).
// Shapes: x (N, F), gamma and beta (F); aux keeps x_hat (N, F) and 1/sigma in column F.
#include <cmath>

#include "autograd/ops.hpp"

namespace orthorl::autograd {

// y = x_hat gamma + beta,  x_hat = (x - mu) / sqrt(var + eps), per row;
// dgamma += sum_rows dy x_hat, dbeta += sum_rows dy,
// dx += rstd (g - mean(g) - x_hat mean(g x_hat)) with g = dy gamma.
template <typename T>
Var layer_norm(Tape<T>& t, Var x, Var gamma, Var beta, double eps) {
  const TensorT<T>& v = t.value(x);
  const int rows = v.rows(), cols = v.cols();
  ORTHORL_CHECK(t.value(gamma).numel() == cols && t.value(beta).numel() == cols,
                "layer_norm: x " + v.shape().str() + " with gamma " +
                    t.value(gamma).shape().str() + " and beta " + t.value(beta).shape().str() +
                    "; accepted: gamma and beta with " + std::to_string(cols) + " elements");
  Node<T>& n = t.push("layer_norm", {x, gamma, beta});
  n.f[0] = eps;
  n.value.resize(v.shape());
  n.aux.resize(Shape{rows, cols + 1});
  const auto g = t.value(gamma).array();
  const auto b = t.value(beta).array();
  for (int r = 0; r < rows; ++r) {
    const auto xr = v.mat().row(r).array();
    const T mu = xr.mean();
    const T var = (xr - mu).square().mean();
    const T rstd = T(1) / std::sqrt(var + T(eps));
    auto xhat = n.aux.mat().row(r).head(cols).array();
    xhat = (xr - mu) * rstd;
    n.aux.mat()(r, cols) = rstd;
    n.value.mat().row(r).array() = xhat * g.transpose() + b.transpose();
  }
  n.backward = [](Tape<T>& t, Node<T>& n) {
    const int rows = n.value.rows(), cols = n.value.cols();
    const auto gam = t.value({n.in[1]}).array();
    const bool need_x = t.requires_grad({n.in[0]});
    for (int r = 0; r < rows; ++r) {
      const auto dy = n.grad.mat().row(r).array();
      const auto xhat = n.aux.mat().row(r).head(cols).array();
      if (t.requires_grad({n.in[1]})) t.grad({n.in[1]}).array() += (dy * xhat).transpose();
      if (t.requires_grad({n.in[2]})) t.grad({n.in[2]}).array() += dy.transpose();
      if (need_x) {
        const T rstd = n.aux.mat()(r, cols);
        const auto gr = dy * gam.transpose();
        const T mean_g = gr.mean();
        const T mean_gx = (gr * xhat).mean();
        t.grad({n.in[0]}).mat().row(r).array() += rstd * (gr - mean_g - xhat * mean_gx);
      }
    }
  };
  return Var{t.size() - 1};
}

template Var layer_norm<float>(Tape<float>&, Var, Var, Var, double);
template Var layer_norm<double>(Tape<double>&, Var, Var, Var, double);

}  // namespace orthorl::autograd
