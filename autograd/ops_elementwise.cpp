// Elementwise ops: binary ops with broadcasting (the rule is stated in ops.hpp), and unary maps.
// Shapes: y the broadcast result of a and b; (R, C) the matrix view of a when a already holds
// y's elements (the fast paths).
#include <algorithm>
#include <cmath>

#include "autograd/ops.hpp"

namespace orthorl::autograd {

namespace {

// How the elements of a and b meet in y. The fast paths take a that holds y's elements and b
// with the same elements, one scalar, a row of C or a column of R; kStrided is every other case.
enum Bcast { kSame = 0, kScalar = 1, kRow = 2, kCol = 3, kStrided = 4 };

struct Pairing {
  Shape y;  // the result's shape
  int mode = kSame;
  int rows = 1, cols = 1;  // fast paths: a as (R, C)
  Shape a, b;              // kStrided: the operands' shapes, a rank-1 (N) read as (N, 1) if so
};

// Extent of s on the k-th axis counted from the last (k = 0), 1 beyond its rank.
int trailing(const Shape& s, int k) { return k < s.rank ? s[s.rank - 1 - k] : 1; }

// A rank-1 (N) facing an operand whose last two extents are (N, 1) is read as that column.
Shape as_column(const Shape& v, const Shape& other) {
  const bool column =
      v.rank == 1 && other.rank >= 2 && trailing(other, 1) == v[0] && trailing(other, 0) == 1;
  return column ? Shape{v[0], 1} : v;
}

// Row-major strides of s along the four padded axes of y, 0 on an axis where s has extent 1.
std::array<int64_t, 4> strides(const Shape& s) {
  std::array<int64_t, 4> st{};
  int64_t step = 1;
  for (int k = 0; k < 4; ++k) {
    const int e = trailing(s, k);
    st[3 - k] = e == 1 ? 0 : step;
    step *= e;
  }
  return st;
}

// Throws: a and b do not broadcast, their extents ea and eb differing on the k-th last axis.
[[noreturn]] void refuse(const char* op, const Shape& a, const Shape& b, int k, int ea, int eb) {
  throw std::invalid_argument(
      std::string(op) + ": " + a.str() + " and " + b.str() + " do not broadcast (axis " +
      std::to_string(-1 - k) + ": " + std::to_string(ea) + " and " + std::to_string(eb) +
      "); accepted: on every axis, counted from the last, equal extents or one of them 1, " +
      "and (N) with (N,1) as one column");
}

// The result shape of a binary op by the rule in ops.hpp, or a throw naming op and shapes.
Shape broadcast_shape(const char* op, const Shape& a, const Shape& b) {
  if (a == b) return a;
  const Shape ac = as_column(a, b), bc = as_column(b, a);
  Shape y;
  y.rank = std::max(ac.rank, bc.rank);
  for (int k = 0; k < y.rank; ++k) {
    const int ea = trailing(ac, k), eb = trailing(bc, k);
    if (ea != eb && ea != 1 && eb != 1) refuse(op, a, b, k, ea, eb);
    y.dims[y.rank - 1 - k] = ea == 1 ? eb : ea;
  }
  return y;
}

// The result shape and the element pairing of a binary op.
Pairing pairing(const char* op, const Shape& a, const Shape& b) {
  Pairing p;
  p.y = broadcast_shape(op, a, b);
  // The fast paths: a holds y's elements, b is the same, a scalar, a row or a column of a.
  const int64_t n = p.y.numel(), nb = b.numel();
  p.mode = kStrided;
  if (a.numel() == n) {
    p.cols = trailing(a, 0);
    for (int k = 1; k < a.rank; ++k) p.rows *= trailing(a, k);
    if (a == b) {
      p.mode = kSame;
    } else if (nb == 1) {
      p.mode = kScalar;
    } else if (nb == p.cols && (b.rank == 1 || (b.rank == 2 && b[0] == 1))) {
      p.mode = kRow;
    } else if (nb == p.rows && b.rank == 2 && b[1] == 1 && a.rank == 2) {
      p.mode = kCol;
    } else if (nb == n) {
      p.mode = kSame;
    }
  }
  // Every other case walks y's padded axes with a stride per operand.
  if (p.mode == kStrided) {
    p.a = as_column(a, b);
    p.b = as_column(b, a);
  }
  return p;
}

// Calls f(iy, ia, ib) for every element of y, in order, with the elements of a and b it pairs.
template <typename F>
inline void for_each_pair(const Pairing& p, F&& f) {
  const int rows = p.rows, cols = p.cols;
  switch (p.mode) {
    case kSame:
      for (int64_t i = 0, n = int64_t(rows) * cols; i < n; ++i) f(i, i, i);
      break;
    case kScalar:
      for (int64_t i = 0, n = int64_t(rows) * cols; i < n; ++i) f(i, i, 0);
      break;
    case kRow:
      for (int r = 0; r < rows; ++r)
        for (int c = 0; c < cols; ++c) f(int64_t(r) * cols + c, int64_t(r) * cols + c, c);
      break;
    case kCol:
      for (int r = 0; r < rows; ++r)
        for (int c = 0; c < cols; ++c) f(int64_t(r) * cols + c, int64_t(r) * cols + c, r);
      break;
    default: {
      // y's extents padded in front to rank 4, a's and b's strides along them.
      const std::array<int, 4> e{trailing(p.y, 3), trailing(p.y, 2), trailing(p.y, 1),
                                 trailing(p.y, 0)};
      const std::array<int64_t, 4> sa = strides(p.a), sb = strides(p.b);
      int64_t iy = 0;
      for (int i0 = 0; i0 < e[0]; ++i0)
        for (int i1 = 0; i1 < e[1]; ++i1)
          for (int i2 = 0; i2 < e[2]; ++i2) {
            const int64_t ia = i0 * sa[0] + i1 * sa[1] + i2 * sa[2];
            const int64_t ib = i0 * sb[0] + i1 * sb[1] + i2 * sb[2];
            for (int i3 = 0; i3 < e[3]; ++i3, ++iy) f(iy, ia + i3 * sa[3], ib + i3 * sb[3]);
          }
      break;
    }
  }
}

// The pairing of a binary op's inputs.
template <typename T>
Pairing pairing_of(const Tape<T>& t, const char* op, Var a, Var b) {
  return pairing(op, t.value(a).shape(), t.value(b).shape());
}

// Pushes a binary node shaped like the broadcast result; a fast path is kept in n.i.
template <typename T>
Node<T>& push_binary(Tape<T>& t, const char* op, Var a, Var b, const Pairing& p) {
  Node<T>& n = t.push(op, {a, b});
  n.i[0] = p.mode;
  n.i[1] = p.rows;
  n.i[2] = p.cols;
  n.value.resize(p.y);
  return n;
}

// The pairing of a binary node in backward: a fast path as kept (its y is not needed), a
// strided one recomputed from the inputs' shapes.
template <typename T>
Pairing pairing_of(const Tape<T>& t, const Node<T>& n) {
  if (n.i[0] == kStrided) return pairing_of(t, n.op, Var{n.in[0]}, Var{n.in[1]});
  Pairing p;
  p.mode = n.i[0];
  p.rows = n.i[1];
  p.cols = n.i[2];
  return p;
}

}  // namespace

// y = a + b;  da += sum_rep dy,  db += sum_rep dy (sum_rep: over the axes an input is repeated)
template <typename T>
Var add(Tape<T>& t, Var a, Var b) {
  const Pairing p = pairing_of(t, "add", a, b);
  Node<T>& n = push_binary(t, "add", a, b, p);
  const T* pa = t.value(a).data();
  const T* pb = t.value(b).data();
  T* py = n.value.data();
  for_each_pair(p, [&](int64_t iy, int64_t ia, int64_t ib) { py[iy] = pa[ia] + pb[ib]; });
  n.backward = [](Tape<T>& t, Node<T>& n) {
    const Pairing p = pairing_of(t, n);
    const T* g = n.grad.data();
    if (t.requires_grad({n.in[0]})) {
      T* da = t.grad({n.in[0]}).data();
      for_each_pair(p, [&](int64_t iy, int64_t ia, int64_t) { da[ia] += g[iy]; });
    }
    if (t.requires_grad({n.in[1]})) {
      T* db = t.grad({n.in[1]}).data();
      for_each_pair(p, [&](int64_t iy, int64_t, int64_t ib) { db[ib] += g[iy]; });
    }
  };
  return Var{t.size() - 1};
}

// y = a - b;  da += sum_rep dy,  db -= sum_rep dy
template <typename T>
Var sub(Tape<T>& t, Var a, Var b) {
  const Pairing p = pairing_of(t, "sub", a, b);
  Node<T>& n = push_binary(t, "sub", a, b, p);
  const T* pa = t.value(a).data();
  const T* pb = t.value(b).data();
  T* py = n.value.data();
  for_each_pair(p, [&](int64_t iy, int64_t ia, int64_t ib) { py[iy] = pa[ia] - pb[ib]; });
  n.backward = [](Tape<T>& t, Node<T>& n) {
    const Pairing p = pairing_of(t, n);
    const T* g = n.grad.data();
    if (t.requires_grad({n.in[0]})) {
      T* da = t.grad({n.in[0]}).data();
      for_each_pair(p, [&](int64_t iy, int64_t ia, int64_t) { da[ia] += g[iy]; });
    }
    if (t.requires_grad({n.in[1]})) {
      T* db = t.grad({n.in[1]}).data();
      for_each_pair(p, [&](int64_t iy, int64_t, int64_t ib) { db[ib] -= g[iy]; });
    }
  };
  return Var{t.size() - 1};
}

// y = a b;  da += sum_rep dy b,  db += sum_rep dy a
template <typename T>
Var mul(Tape<T>& t, Var a, Var b) {
  const Pairing p = pairing_of(t, "mul", a, b);
  Node<T>& n = push_binary(t, "mul", a, b, p);
  const T* pa = t.value(a).data();
  const T* pb = t.value(b).data();
  T* py = n.value.data();
  for_each_pair(p, [&](int64_t iy, int64_t ia, int64_t ib) { py[iy] = pa[ia] * pb[ib]; });
  n.backward = [](Tape<T>& t, Node<T>& n) {
    const Pairing p = pairing_of(t, n);
    const T* g = n.grad.data();
    const T* pa = t.value({n.in[0]}).data();
    const T* pb = t.value({n.in[1]}).data();
    if (t.requires_grad({n.in[0]})) {
      T* da = t.grad({n.in[0]}).data();
      for_each_pair(p, [&](int64_t iy, int64_t ia, int64_t ib) { da[ia] += g[iy] * pb[ib]; });
    }
    if (t.requires_grad({n.in[1]})) {
      T* db = t.grad({n.in[1]}).data();
      for_each_pair(p, [&](int64_t iy, int64_t ia, int64_t ib) { db[ib] += g[iy] * pa[ia]; });
    }
  };
  return Var{t.size() - 1};
}

// y = a / b;  da += sum_rep dy / b,  db -= sum_rep dy y / b
template <typename T>
Var div(Tape<T>& t, Var a, Var b) {
  const Pairing p = pairing_of(t, "div", a, b);
  Node<T>& n = push_binary(t, "div", a, b, p);
  const T* pa = t.value(a).data();
  const T* pb = t.value(b).data();
  T* py = n.value.data();
  for_each_pair(p, [&](int64_t iy, int64_t ia, int64_t ib) { py[iy] = pa[ia] / pb[ib]; });
  n.backward = [](Tape<T>& t, Node<T>& n) {
    const Pairing p = pairing_of(t, n);
    const T* g = n.grad.data();
    const T* pb = t.value({n.in[1]}).data();
    const T* py = n.value.data();
    if (t.requires_grad({n.in[0]})) {
      T* da = t.grad({n.in[0]}).data();
      for_each_pair(p, [&](int64_t iy, int64_t ia, int64_t ib) { da[ia] += g[iy] / pb[ib]; });
    }
    if (t.requires_grad({n.in[1]})) {
      T* db = t.grad({n.in[1]}).data();
      for_each_pair(p, [&](int64_t iy, int64_t, int64_t ib) { db[ib] -= g[iy] * py[iy] / pb[ib]; });
    }
  };
  return Var{t.size() - 1};
}

namespace {

// y = min(a, b) or max(a, b) with broadcasting; the gradient goes to the selected input, to a
// on ties. Values are std::min / std::max, as Eigen's min() and max() compute them.
template <typename T, bool kMax>
Var select(Tape<T>& t, Var a, Var b, const char* op) {
  const Pairing p = pairing_of(t, op, a, b);
  Node<T>& n = push_binary(t, op, a, b, p);
  const T* pa = t.value(a).data();
  const T* pb = t.value(b).data();
  T* py = n.value.data();
  for_each_pair(p, [&](int64_t iy, int64_t ia, int64_t ib) {
    py[iy] = kMax ? std::max(pa[ia], pb[ib]) : std::min(pa[ia], pb[ib]);
  });
  n.backward = [](Tape<T>& t, Node<T>& n) {
    const Pairing p = pairing_of(t, n);
    const T* g = n.grad.data();
    const T* pa = t.value({n.in[0]}).data();
    const T* pb = t.value({n.in[1]}).data();
    auto picks_a = [](T u, T v) { return kMax ? u >= v : u <= v; };
    if (t.requires_grad({n.in[0]})) {
      T* da = t.grad({n.in[0]}).data();
      for_each_pair(p, [&](int64_t iy, int64_t ia, int64_t ib) {
        da[ia] += picks_a(pa[ia], pb[ib]) ? g[iy] : T(0);
      });
    }
    if (t.requires_grad({n.in[1]})) {
      T* db = t.grad({n.in[1]}).data();
      for_each_pair(p, [&](int64_t iy, int64_t ia, int64_t ib) {
        db[ib] += picks_a(pa[ia], pb[ib]) ? T(0) : g[iy];
      });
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
