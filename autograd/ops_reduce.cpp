// Reductions (sum, mean, max) and the row normalisers softmax and log_softmax.
// Shapes: x (R, C) as a matrix; axis 0 reduces over rows -> (1, C), axis 1 over columns -> (R, 1).
#include <cmath>

#include "autograd/ops.hpp"

namespace orthorl::autograd {

namespace {

Shape reduced_shape(const char* op, int rows, int cols, int axis) {
  ORTHORL_CHECK(axis == 0 || axis == 1, std::string(op) + ": axis " + std::to_string(axis) +
                                            " not accepted; accepted: 0 (rows) or 1 (columns)");
  return axis == 0 ? Shape{1, cols} : Shape{rows, 1};
}

// Scalar reduction: y = scale * sum(x); dx += scale dy.
template <typename T>
Var total(Tape<T>& t, Var x, const char* op, bool average) {
  const TensorT<T>& v = t.value(x);
  ORTHORL_CHECK(v.numel() > 0, std::string(op) + ": empty input " + v.shape().str());
  Node<T>& n = t.push(op, {x});
  n.f[0] = average ? 1.0 / double(v.numel()) : 1.0;
  n.value.resize(Shape{1});
  n.value[0] = T(v.array().sum() * T(n.f[0]));
  n.backward = [](Tape<T>& t, Node<T>& n) {
    t.grad({n.in[0]}).array() += n.grad[0] * T(n.f[0]);
  };
  return Var{t.size() - 1};
}

// Axis reduction: y = scale * sum along axis (kept); dx += scale dy broadcast back.
template <typename T>
Var along(Tape<T>& t, Var x, int axis, const char* op, bool average) {
  const TensorT<T>& v = t.value(x);
  const Shape s = reduced_shape(op, v.rows(), v.cols(), axis);
  Node<T>& n = t.push(op, {x});
  n.i[0] = axis;
  n.f[0] = average ? 1.0 / double(axis == 0 ? v.rows() : v.cols()) : 1.0;
  n.value.resize(s);
  if (axis == 0) {
    n.value.mat() = v.mat().colwise().sum() * T(n.f[0]);
  } else {
    n.value.mat() = v.mat().rowwise().sum() * T(n.f[0]);
  }
  n.backward = [](Tape<T>& t, Node<T>& n) {
    auto dx = t.grad({n.in[0]}).mat();
    const T scale = T(n.f[0]);
    // Row by row: a broadcast expression of Eigen's would build a temporary on the heap.
    const auto g = n.grad.mat();
    for (int r = 0; r < dx.rows(); ++r) {
      if (n.i[0] == 0) {
        dx.row(r) += g.row(0) * scale;
      } else {
        dx.row(r).array() += g(r, 0) * scale;
      }
    }
  };
  return Var{t.size() - 1};
}

}  // namespace

template <typename T>
Var sum(Tape<T>& t, Var x) {
  return total(t, x, "sum", false);
}
template <typename T>
Var mean(Tape<T>& t, Var x) {
  return total(t, x, "mean", true);
}
template <typename T>
Var sum(Tape<T>& t, Var x, int axis) {
  return along(t, x, axis, "sum_axis", false);
}
template <typename T>
Var mean(Tape<T>& t, Var x, int axis) {
  return along(t, x, axis, "mean_axis", true);
}

// y = max along axis (kept), argmax in t.indices(y) (first maximum wins);
// dx[argmax] += dy.
template <typename T>
Var max(Tape<T>& t, Var x, int axis) {
  const TensorT<T>& v = t.value(x);
  const int rows = v.rows(), cols = v.cols();
  const Shape s = reduced_shape("max", rows, cols, axis);
  ORTHORL_CHECK(v.numel() > 0, "max: empty input " + v.shape().str());
  Node<T>& n = t.push("max", {x});
  n.i[0] = axis;
  n.value.resize(s);
  const int outer = axis == 0 ? cols : rows, inner = axis == 0 ? rows : cols;
  n.index.resize(outer);
  for (int o = 0; o < outer; ++o) {
    int best = 0;
    // Element k of line o: column o down the rows (axis 0), or row o across the columns.
    const T* p = v.data() + (axis == 0 ? o : int64_t(o) * cols);
    const int64_t step = axis == 0 ? cols : 1;
    T m = p[0];
    for (int k = 1; k < inner; ++k) {
      const T e = p[k * step];
      if (e > m) m = e, best = k;
    }
    n.value[o] = m;
    n.index[o] = best;
  }
  n.backward = [](Tape<T>& t, Node<T>& n) {
    TensorT<T>& dx = t.grad({n.in[0]});
    const int cols = dx.cols();
    for (int o = 0; o < int(n.index.size()); ++o) {
      const int64_t at = n.i[0] == 0 ? int64_t(n.index[o]) * cols + o
                                     : int64_t(o) * cols + n.index[o];
      dx[at] += n.grad[o];
    }
  };
  return Var{t.size() - 1};
}

// y_ij = e^(x_ij - m_i) / sum_j e^(x_ij - m_i);  dx_ij += y_ij (dy_ij - sum_j dy_ij y_ij)
template <typename T>
Var softmax(Tape<T>& t, Var x) {
  const TensorT<T>& v = t.value(x);
  Node<T>& n = t.push("softmax", {x});
  n.value.resize(v.shape());
  auto y = n.value.mat();
  // Row by row, so that no row-max vector is built on the heap.
  for (int r = 0; r < y.rows(); ++r) {
    y.row(r) = (v.mat().row(r).array() - v.mat().row(r).maxCoeff()).exp().matrix();
    y.row(r) /= y.row(r).sum();
  }
  n.backward = [](Tape<T>& t, Node<T>& n) {
    const auto y = n.value.mat().array();
    const auto g = n.grad.mat().array();
    auto dx = t.grad({n.in[0]}).mat().array();
    for (int r = 0; r < y.rows(); ++r) {
      const T dot = (g.row(r) * y.row(r)).sum();
      dx.row(r) += y.row(r) * (g.row(r) - dot);
    }
  };
  return Var{t.size() - 1};
}

// y_ij = x_ij - m_i - log sum_j e^(x_ij - m_i);  dx_ij += dy_ij - softmax_ij sum_j dy_ij
template <typename T>
Var log_softmax(Tape<T>& t, Var x) {
  const TensorT<T>& v = t.value(x);
  Node<T>& n = t.push("log_softmax", {x});
  n.value.resize(v.shape());
  auto y = n.value.mat();
  // Row by row, so that no row-max vector is built on the heap.
  for (int r = 0; r < y.rows(); ++r) {
    y.row(r).array() = v.mat().row(r).array() - v.mat().row(r).maxCoeff();
    y.row(r).array() -= std::log(y.row(r).array().exp().sum());
  }
  n.backward = [](Tape<T>& t, Node<T>& n) {
    const auto y = n.value.mat().array();
    const auto g = n.grad.mat().array();
    auto dx = t.grad({n.in[0]}).mat().array();
    for (int r = 0; r < y.rows(); ++r) dx.row(r) += g.row(r) - y.row(r).exp() * g.row(r).sum();
  };
  return Var{t.size() - 1};
}

#define ORTHORL_INSTANTIATE(T)                   \
  template Var sum<T>(Tape<T>&, Var);            \
  template Var mean<T>(Tape<T>&, Var);           \
  template Var sum<T>(Tape<T>&, Var, int);       \
  template Var mean<T>(Tape<T>&, Var, int);      \
  template Var max<T>(Tape<T>&, Var, int);       \
  template Var softmax<T>(Tape<T>&, Var);        \
  template Var log_softmax<T>(Tape<T>&, Var);
ORTHORL_INSTANTIATE(float)
ORTHORL_INSTANTIATE(double)

}  // namespace orthorl::autograd
