// Distributions: the diagonal Gaussian's log-density and entropy, each one fused node.
// Shapes: M = rows (a minibatch), A = action elements; mean (M, A), log_std (1, A) or (A), x and
// u (M, A). Composed of primitives the log-density would take eight nodes and four (M, A)
// temporaries per minibatch; fused, its backward reads the saved u alone.
#include <cmath>
#include <numbers>

#include "autograd/ops.hpp"

namespace orthorl::autograd {

// y_i = sum_j -0.5 u_ij^2 - log_std_j - 0.5 log 2 pi,  u_ij = (x_ij - mean_ij) / sigma_j.
//   d mean_ij    += dy_i u_ij / sigma_j                (d/d mean of -0.5 u^2)
//   d log_std_j  += sum_i dy_i (u_ij^2 - 1)            (d/d log sigma of -0.5 u^2 - log sigma)
template <typename T>
Var gaussian_log_prob(Tape<T>& t, Var mean, Var log_std, const TensorT<T>& x) {
  const TensorT<T>& mu = t.value(mean);
  const TensorT<T>& ls = t.value(log_std);
  const int m = mu.rows(), a = mu.cols();
  ORTHORL_CHECK(x.rows() == m && x.cols() == a && ls.numel() == a,
                "gaussian_log_prob: mean " + mu.shape().str() + ", log_std " + ls.shape().str() +
                    ", x " + x.shape().str() + ": expected mean and x (M,A), log_std (1,A)");
  Node<T>& n = t.push("gaussian_log_prob", {mean, log_std});
  n.aux.resize(Shape{m, a});  // u
  n.value.resize(Shape{m, 1});
  const double half_log_2pi = 0.5 * std::log(2 * std::numbers::pi);
  double log_std_sum = 0;
  for (int j = 0; j < a; ++j) log_std_sum += ls[j];
  for (int r = 0; r < m; ++r) {
    double sq = 0;
    for (int j = 0; j < a; ++j) {
      const T u = (x[int64_t(r) * a + j] - mu[int64_t(r) * a + j]) * std::exp(-ls[j]);
      n.aux[int64_t(r) * a + j] = u;
      sq += double(u) * double(u);
    }
    n.value[r] = T(-0.5 * sq - log_std_sum - a * half_log_2pi);
  }
  n.backward = [](Tape<T>& t, Node<T>& n) {
    const int m = n.aux.rows(), a = n.aux.cols();
    const TensorT<T>& ls = t.value({n.in[1]});
    if (t.requires_grad({n.in[0]})) {
      TensorT<T>& dmu = t.grad({n.in[0]});
      for (int r = 0; r < m; ++r)
        for (int j = 0; j < a; ++j)
          dmu[int64_t(r) * a + j] += n.grad[r] * n.aux[int64_t(r) * a + j] * std::exp(-ls[j]);
    }
    if (t.requires_grad({n.in[1]})) {
      TensorT<T>& dls = t.grad({n.in[1]});
      for (int j = 0; j < a; ++j) {
        T g = 0;
        for (int r = 0; r < m; ++r) {
          const T u = n.aux[int64_t(r) * a + j];
          g += n.grad[r] * (u * u - 1);
        }
        dls[j] += g;
      }
    }
  };
  return Var{t.size() - 1};
}

// y = sum_j log_std_j + 0.5 A (1 + log 2 pi);  d log_std_j += dy.
template <typename T>
Var gaussian_entropy(Tape<T>& t, Var log_std) {
  const TensorT<T>& ls = t.value(log_std);
  ORTHORL_CHECK(ls.numel() > 0, "gaussian_entropy: empty log_std " + ls.shape().str());
  Node<T>& n = t.push("gaussian_entropy", {log_std});
  n.value.resize(Shape{1});
  double sum = 0;
  for (int64_t j = 0; j < ls.numel(); ++j) sum += ls[j];
  n.value[0] = T(sum + 0.5 * double(ls.numel()) * (1 + std::log(2 * std::numbers::pi)));
  n.backward = [](Tape<T>& t, Node<T>& n) { t.grad({n.in[0]}).array() += n.grad[0]; };
  return Var{t.size() - 1};
}

template Var gaussian_log_prob<float>(Tape<float>&, Var, Var, const Tensor&);
template Var gaussian_log_prob<double>(Tape<double>&, Var, Var, const Tensor64&);
template Var gaussian_entropy<float>(Tape<float>&, Var);
template Var gaussian_entropy<double>(Tape<double>&, Var);

}  // namespace orthorl::autograd
