// Elementwise ops: binary ops with broadcasting, and unary maps.
// Shapes: a (R, C) seen as a matrix; b as a, a scalar, a row (C) or a column (R, 1).
#include <cmath>

#include "autograd/ops.hpp"

namespace orthorl::autograd {

namespace {

// How b is broadcast against a.
enum Bcast { kSame = 0, kScalar = 1, kRow = 2, kCol = 3 };

Bcast broadcast_mode(const char* op, const Shape& a, const Shape& b, int rows, int cols) {
  if (a == b) return kSame;
  const int64_t nb = b.numel();
  if (nb == 1) return kScalar;
  if (nb == cols && (b.rank == 1 || (b.rank == 2 && b[0] == 1))) return kRow;
  if (nb == rows && b.rank == 2 && b[1] == 1 && a.rank == 2) return kCol;
  throw std::invalid_argument(std::string(op) + ": " + a.str() + " and " + b.str() +
                              " do not broadcast; accepted for b: " + a.str() + ", a scalar, (" +
                              std::to_string(cols) + ") or (1," + std::to_string(cols) +
                              ") row, (" + std::to_string(rows) + ",1) column");
}

// Calls f(ia, ib) for every element of a and the element of b broadcast onto it.
template <typename F>
inline void for_each_pair(int rows, int cols, int mode, F&& f) {
  switch (mode) {
    case kSame:
      for (int64_t i = 0, n = int64_t(rows) * cols; i < n; ++i) f(i, i);
      break;
    case kScalar:
      for (int64_t i = 0, n = int64_t(rows) * cols; i < n; ++i) f(i, 0);
      break;
    case kRow:
      for (int r = 0; r < rows; ++r)
        for (int c = 0; c < cols; ++c) f(int64_t(r) * cols + c, c);
      break;
    default:
      for (int r = 0; r < rows; ++r)
        for (int c = 0; c < cols; ++c) f(int64_t(r) * cols + c, r);
      break;
  }
}

// Pushes a binary node: output shaped like a, the broadcast mode kept in n.i[0].
template <typename T>
Node<T>& push_binary(Tape<T>& t, const char* op, Var a, Var b) {
  const TensorT<T>& x = t.value(a);
  const int mode = broadcast_mode(op, x.shape(), t.value(b).shape(), x.rows(), x.cols());
  Node<T>& n = t.push(op, {a, b});
  n.value.resize(x.shape());
  n.i[0] = mode;
  return n;
}

}  // namespace

// y = a + b;  da += dy,  db += reduce(dy)
template <typename T>
Var add(Tape<T>& t, Var a, Var b) {
  Node<T>& n = push_binary(t, "add", a, b);
  const T* pa = t.value(a).data();
  const T* pb = t.value(b).data();
  T* py = n.value.data();
  for_each_pair(n.value.rows(), n.value.cols(), n.i[0],
                [&](int64_t ia, int64_t ib) { py[ia] = pa[ia] + pb[ib]; });
  n.backward = [](Tape<T>& t, Node<T>& n) {
    const T* g = n.grad.data();
    if (t.requires_grad({n.in[0]})) t.grad({n.in[0]}).array() += n.grad.array();
    if (t.requires_grad({n.in[1]})) {
      T* db = t.grad({n.in[1]}).data();
      for_each_pair(n.value.rows(), n.value.cols(), n.i[0],
                    [&](int64_t ia, int64_t ib) { db[ib] += g[ia]; });
    }
  };
  return Var{t.size() - 1};
}

// y = a - b;  da += dy,  db -= reduce(dy)
template <typename T>
Var sub(Tape<T>& t, Var a, Var b) {
  Node<T>& n = push_binary(t, "sub", a, b);
  const T* pa = t.value(a).data();
  const T* pb = t.value(b).data();
  T* py = n.value.data();
  for_each_pair(n.value.rows(), n.value.cols(), n.i[0],
                [&](int64_t ia, int64_t ib) { py[ia] = pa[ia] - pb[ib]; });
  n.backward = [](Tape<T>& t, Node<T>& n) {
    const T* g = n.grad.data();
    if (t.requires_grad({n.in[0]})) t.grad({n.in[0]}).array() += n.grad.array();
    if (t.requires_grad({n.in[1]})) {
      T* db = t.grad({n.in[1]}).data();
      for_each_pair(n.value.rows(), n.value.cols(), n.i[0],
                    [&](int64_t ia, int64_t ib) { db[ib] -= g[ia]; });
    }
  };
  return Var{t.size() - 1};
}

// y = a b;  da += dy b,  db += reduce(dy a)
template <typename T>
Var mul(Tape<T>& t, Var a, Var b) {
  Node<T>& n = push_binary(t, "mul", a, b);
  const T* pa = t.value(a).data();
  const T* pb = t.value(b).data();
  T* py = n.value.data();
  for_each_pair(n.value.rows(), n.value.cols(), n.i[0],
                [&](int64_t ia, int64_t ib) { py[ia] = pa[ia] * pb[ib]; });
  n.backward = [](Tape<T>& t, Node<T>& n) {
    const T* g = n.grad.data();
    const T* pa = t.value({n.in[0]}).data();
    const T* pb = t.value({n.in[1]}).data();
    const int rows = n.value.rows(), cols = n.value.cols();
    if (t.requires_grad({n.in[0]})) {
      T* da = t.grad({n.in[0]}).data();
      for_each_pair(rows, cols, n.i[0], [&](int64_t ia, int64_t ib) { da[ia] += g[ia] * pb[ib]; });
    }
    if (t.requires_grad({n.in[1]})) {
      T* db = t.grad({n.in[1]}).data();
      for_each_pair(rows, cols, n.i[0], [&](int64_t ia, int64_t ib) { db[ib] += g[ia] * pa[ia]; });
    }
  };
  return Var{t.size() - 1};
}

// y = a / b;  da += dy / b,  db += reduce(-dy y / b)
template <typename T>
Var div(Tape<T>& t, Var a, Var b) {
  Node<T>& n = push_binary(t, "div", a, b);
  const T* pa = t.value(a).data();
  const T* pb = t.value(b).data();
  T* py = n.value.data();
  for_each_pair(n.value.rows(), n.value.cols(), n.i[0],
                [&](int64_t ia, int64_t ib) { py[ia] = pa[ia] / pb[ib]; });
  n.backward = [](Tape<T>& t, Node<T>& n) {
    const T* g = n.grad.data();
    const T* pb = t.value({n.in[1]}).data();
    const T* py = n.value.data();
    const int rows = n.value.rows(), cols = n.value.cols();
    if (t.requires_grad({n.in[0]})) {
      T* da = t.grad({n.in[0]}).data();
      for_each_pair(rows, cols, n.i[0], [&](int64_t ia, int64_t ib) { da[ia] += g[ia] / pb[ib]; });
    }
    if (t.requires_grad({n.in[1]})) {
      T* db = t.grad({n.in[1]}).data();
      for_each_pair(rows, cols, n.i[0],
                    [&](int64_t ia, int64_t ib) { db[ib] -= g[ia] * py[ia] / pb[ib]; });
    }
  };
  return Var{t.size() - 1};
}

namespace {

// y = min(a, b) or max(a, b) of equal shapes; the gradient goes to the selected input (a on ties).
template <typename T, bool kMax>
Var select(Tape<T>& t, Var a, Var b, const char* op) {
  const TensorT<T>& x = t.value(a);
  const TensorT<T>& z = t.value(b);
  ORTHORL_CHECK(x.shape() == z.shape(),
                std::string(op) + ": " + x.shape().str() + " and " + z.shape().str() +
                    " differ; accepted: equal shapes");
  Node<T>& n = t.push(op, {a, b});
  n.value.resize(x.shape());
  if constexpr (kMax) {
    n.value.array() = x.array().max(z.array());
  } else {
    n.value.array() = x.array().min(z.array());
  }
  n.backward = [](Tape<T>& t, Node<T>& n) {
    const auto xa = t.value({n.in[0]}).array();
    const auto za = t.value({n.in[1]}).array();
    // The gradient goes to a where a is selected (a on ties), to b elsewhere; no temporaries.
    auto route = [&](const auto& pick_a) {
      if (t.requires_grad({n.in[0]}))
        t.grad({n.in[0]}).array() += pick_a.select(n.grad.array(), T(0));
      if (t.requires_grad({n.in[1]}))
        t.grad({n.in[1]}).array() += pick_a.select(T(0), n.grad.array());
    };
    if constexpr (kMax) {
      route(xa >= za);
    } else {
      route(xa <= za);
    }
  };
  return Var{t.size() - 1};
}

// Pushes a unary node shaped like x.
template <typename T>
Node<T>& push_unary(Tape<T>& t, const char* op, Var x) {
  const Shape s = t.value(x).shape();
  Node<T>& n = t.push(op, {x});
  n.value.resize(s);
  return n;
}

}  // namespace

template <typename T>
Var minimum(Tape<T>& t, Var a, Var b) {
  return select<T, false>(t, a, b, "minimum");
}
template <typename T>
Var maximum(Tape<T>& t, Var a, Var b) {
  return select<T, true>(t, a, b, "maximum");
}

// y = -x;  dx -= dy
template <typename T>
Var neg(Tape<T>& t, Var x) {
  Node<T>& n = push_unary(t, "neg", x);
  n.value.array() = -t.value(x).array();
  n.backward = [](Tape<T>& t, Node<T>& n) { t.grad({n.in[0]}).array() -= n.grad.array(); };
  return Var{t.size() - 1};
}

// y = x + c;  dx += dy
template <typename T>
Var add_scalar(Tape<T>& t, Var x, double c) {
  Node<T>& n = push_unary(t, "add_scalar", x);
  n.value.array() = t.value(x).array() + T(c);
  n.backward = [](Tape<T>& t, Node<T>& n) { t.grad({n.in[0]}).array() += n.grad.array(); };
  return Var{t.size() - 1};
}

// y = c x;  dx += c dy
template <typename T>
Var mul_scalar(Tape<T>& t, Var x, double c) {
  Node<T>& n = push_unary(t, "mul_scalar", x);
  n.f[0] = c;
  n.value.array() = t.value(x).array() * T(c);
  n.backward = [](Tape<T>& t, Node<T>& n) {
    t.grad({n.in[0]}).array() += n.grad.array() * T(n.f[0]);
  };
  return Var{t.size() - 1};
}

// y = max(x, 0);  dx += dy [x > 0]
template <typename T>
Var relu(Tape<T>& t, Var x) {
  Node<T>& n = push_unary(t, "relu", x);
  n.value.array() = t.value(x).array().max(T(0));
  n.backward = [](Tape<T>& t, Node<T>& n) {
    t.grad({n.in[0]}).array() += (n.value.array() > T(0)).select(n.grad.array(), T(0));
  };
  return Var{t.size() - 1};
}

// y = tanh(x);  dx += dy (1 - y^2)
template <typename T>
Var tanh(Tape<T>& t, Var x) {
  Node<T>& n = push_unary(t, "tanh", x);
  n.value.array() = t.value(x).array().tanh();
  n.backward = [](Tape<T>& t, Node<T>& n) {
    t.grad({n.in[0]}).array() += n.grad.array() * (T(1) - n.value.array().square());
  };
  return Var{t.size() - 1};
}

// y = e^x;  dx += dy y
template <typename T>
Var exp(Tape<T>& t, Var x) {
  Node<T>& n = push_unary(t, "exp", x);
  n.value.array() = t.value(x).array().exp();
  n.backward = [](Tape<T>& t, Node<T>& n) {
    t.grad({n.in[0]}).array() += n.grad.array() * n.value.array();
  };
  return Var{t.size() - 1};
}

// y = ln x;  dx += dy / x
template <typename T>
Var log(Tape<T>& t, Var x) {
  Node<T>& n = push_unary(t, "log", x);
  n.value.array() = t.value(x).array().log();
  n.backward = [](Tape<T>& t, Node<T>& n) {
    t.grad({n.in[0]}).array() += n.grad.array() / t.value({n.in[0]}).array();
  };
  return Var{t.size() - 1};
}

// y = x^2;  dx += 2 x dy
template <typename T>
Var square(Tape<T>& t, Var x) {
  Node<T>& n = push_unary(t, "square", x);
  n.value.array() = t.value(x).array().square();
  n.backward = [](Tape<T>& t, Node<T>& n) {
    t.grad({n.in[0]}).array() += T(2) * t.value({n.in[0]}).array() * n.grad.array();
  };
  return Var{t.size() - 1};
}

// y = sqrt(x);  dx += dy / (2 y)
template <typename T>
Var sqrt(Tape<T>& t, Var x) {
  Node<T>& n = push_unary(t, "sqrt", x);
  n.value.array() = t.value(x).array().sqrt();
  n.backward = [](Tape<T>& t, Node<T>& n) {
    t.grad({n.in[0]}).array() += n.grad.array() / (T(2) * n.value.array());
  };
  return Var{t.size() - 1};
}

// y = |x|;  dx += dy sign(x)
template <typename T>
Var abs(Tape<T>& t, Var x) {
  Node<T>& n = push_unary(t, "abs", x);
  n.value.array() = t.value(x).array().abs();
  n.backward = [](Tape<T>& t, Node<T>& n) {
    t.grad({n.in[0]}).array() += n.grad.array() * t.value({n.in[0]}).array().sign();
  };
  return Var{t.size() - 1};
}

// y = min(max(x, lo), hi);  dx += dy [lo <= x <= hi], bounds included as in torch.clamp
template <typename T>
Var clamp(Tape<T>& t, Var x, double lo, double hi) {
  ORTHORL_CHECK(lo <= hi, "clamp: lo " + std::to_string(lo) + " > hi " + std::to_string(hi));
  Node<T>& n = push_unary(t, "clamp", x);
  n.f = {lo, hi};
  n.value.array() = t.value(x).array().max(T(lo)).min(T(hi));
  n.backward = [](Tape<T>& t, Node<T>& n) {
    const auto xa = t.value({n.in[0]}).array();
    t.grad({n.in[0]}).array() += (xa >= T(n.f[0]) && xa <= T(n.f[1])).select(n.grad.array(), T(0));
  };
  return Var{t.size() - 1};
}

#define ORTHORL_INSTANTIATE(T)                                  \
  template Var add<T>(Tape<T>&, Var, Var);                      \
  template Var sub<T>(Tape<T>&, Var, Var);                      \
  template Var mul<T>(Tape<T>&, Var, Var);                      \
  template Var div<T>(Tape<T>&, Var, Var);                      \
  template Var minimum<T>(Tape<T>&, Var, Var);                  \
  template Var maximum<T>(Tape<T>&, Var, Var);                  \
  template Var neg<T>(Tape<T>&, Var);                           \
  template Var add_scalar<T>(Tape<T>&, Var, double);            \
  template Var mul_scalar<T>(Tape<T>&, Var, double);            \
  template Var relu<T>(Tape<T>&, Var);                          \
  template Var tanh<T>(Tape<T>&, Var);                          \
  template Var exp<T>(Tape<T>&, Var);                           \
  template Var log<T>(Tape<T>&, Var);                           \
  template Var square<T>(Tape<T>&, Var);                        \
  template Var sqrt<T>(Tape<T>&, Var);                          \
  template Var abs<T>(Tape<T>&, Var);                           \
  template Var clamp<T>(Tape<T>&, Var, double, double);
ORTHORL_INSTANTIATE(float)
ORTHORL_INSTANTIATE(double)

}  // namespace orthorl::autograd
