// Shape ops: reshape, flatten, permute, concat, row slices, per-row gather, stop_gradient.
// Shapes: N = rows (batch), A, B = column counts; H, W, C = image height, width, channels.
#include "autograd/ops.hpp"
#include "tensor/gemm.hpp"

namespace orthorl::autograd {

namespace {

// Calls f(iy, ix) for every element of y = permute(x, perm), with the element of x it copies:
// y's axis k is x's axis perm[k]. Axes are padded in front to rank 4. Blocks of y's first axis
// run on up to gemm_threads() threads, each in y's order: they hold disjoint elements of y and,
// perm being one-to-one, of x.
template <typename F>
void for_each_permuted(const Shape& xs, const std::array<int, 8>& perm, F&& f) {
  std::array<int64_t, 4> xstride{};
  int64_t step = 1;
  for (int k = xs.rank - 1; k >= 0; --k) {
    xstride[k] = step;
    step *= xs[k];
  }
  std::array<int, 4> e{1, 1, 1, 1};
  std::array<int64_t, 4> st{};
  for (int k = 0, pad = 4 - xs.rank; k < xs.rank; ++k) {
    e[pad + k] = xs[perm[k]];
    st[pad + k] = xstride[perm[k]];
  }
  const int blocks = std::max(1, int(std::min<int64_t>(e[0], stream_blocks(xs.numel()))));
  const int span = (e[0] + blocks - 1) / blocks;
  for_each_block(blocks, [&](int b) {
    int64_t iy = int64_t(b) * span * e[1] * e[2] * e[3];
    for (int i0 = b * span; i0 < std::min(e[0], (b + 1) * span); ++i0)
      for (int i1 = 0; i1 < e[1]; ++i1)
        for (int i2 = 0; i2 < e[2]; ++i2) {
          const int64_t base = i0 * st[0] + i1 * st[1] + i2 * st[2];
          for (int i3 = 0; i3 < e[3]; ++i3, ++iy) f(iy, base + i3 * st[3]);
        }
  });
}

}  // namespace

// y = x under shape s (same elements in the same order);  dx += dy
template <typename T>
Var reshape(Tape<T>& t, Var x, const Shape& s) {
  const TensorT<T>& v = t.value(x);
  ORTHORL_CHECK(s.numel() == v.numel(), "reshape: " + v.shape().str() + " -> " + s.str() +
                                            ": element counts differ");
  Node<T>& n = t.push("reshape", {x});
  n.value.resize(s);
  n.value.array() = v.array();
  n.backward = [](Tape<T>& t, Node<T>& n) { t.grad({n.in[0]}).array() += n.grad.array(); };
  return Var{t.size() - 1};
}

// (N, d1, ..., dk) -> (N, d1 ... dk)
template <typename T>
Var flatten(Tape<T>& t, Var x) {
  const Shape& s = t.value(x).shape();
  ORTHORL_CHECK(s.rank >= 1, "flatten: needs rank >= 1, got " + s.str());
  return reshape(t, x, Shape{s[0], int(s.numel() / std::max(1, s[0]))});
}

// y = x with its axes reordered, y.dim(k) = x.dim(axes[k]);  dx += dy moved back
template <typename T>
Var permute(Tape<T>& t, Var x, std::initializer_list<int> axes) {
  const TensorT<T>& v = t.value(x);
  const Shape& s = v.shape();
  std::array<int, 8> perm{};
  std::array<bool, 4> seen{};
  bool ok = int(axes.size()) == s.rank;
  for (int k = 0; int a : axes) {
    ok = ok && a >= 0 && a < s.rank && !seen[a];
    if (!ok) break;
    seen[a] = true;
    perm[k++] = a;
  }
  if (!ok) {
    std::string list;
    for (int a : axes) list += (list.empty() ? "" : ",") + std::to_string(a);
    throw std::invalid_argument("permute: axes {" + list + "} for " + s.str() +
                                "; accepted: each of 0.." + std::to_string(s.rank - 1) +
                                " exactly once");
  }
  Shape ys = s;
  for (int k = 0; k < s.rank; ++k) ys.dims[k] = s[perm[k]];
  Node<T>& n = t.push("permute", {x});
  n.i = perm;
  n.value.resize(ys);
  const T* px = v.data();
  T* py = n.value.data();
  for_each_permuted(s, perm, [&](int64_t iy, int64_t ix) { py[iy] = px[ix]; });
  n.backward = [](Tape<T>& t, Node<T>& n) {
    const T* g = n.grad.data();
    T* dx = t.grad({n.in[0]}).data();
    for_each_permuted(t.value({n.in[0]}).shape(), n.i,
                      [&](int64_t iy, int64_t ix) { dx[ix] += g[iy]; });
  };
  return Var{t.size() - 1};
}

// y = [a, b] along columns: (N,A), (N,B) -> (N, A+B);  da += dy[:, :A],  db += dy[:, A:]
template <typename T>
Var concat(Tape<T>& t, Var a, Var b) {
  const TensorT<T>& x = t.value(a);
  const TensorT<T>& z = t.value(b);
  ORTHORL_CHECK(x.rank() == 2 && z.rank() == 2 && x.dim(0) == z.dim(0),
                "concat: " + x.shape().str() + " and " + z.shape().str() +
                    ": accepted: rank 2 with equal row counts");
  Node<T>& n = t.push("concat", {a, b});
  n.value.resize(Shape{x.dim(0), x.dim(1) + z.dim(1)});
  n.value.mat().leftCols(x.dim(1)) = x.mat();
  n.value.mat().rightCols(z.dim(1)) = z.mat();
  n.backward = [](Tape<T>& t, Node<T>& n) {
    const int ca = t.value({n.in[0]}).cols(), cb = t.value({n.in[1]}).cols();
    if (t.requires_grad({n.in[0]})) t.grad({n.in[0]}).mat() += n.grad.mat().leftCols(ca);
    if (t.requires_grad({n.in[1]})) t.grad({n.in[1]}).mat() += n.grad.mat().rightCols(cb);
  };
  return Var{t.size() - 1};
}

// y = x[begin:end] (rows of the matrix view);  dx[begin:end] += dy
template <typename T>
Var slice_rows(Tape<T>& t, Var x, int begin, int end) {
  const TensorT<T>& v = t.value(x);
  ORTHORL_CHECK(0 <= begin && begin < end && end <= v.rows(),
                "slice_rows: [" + std::to_string(begin) + ", " + std::to_string(end) +
                    ") of " + v.shape().str() + "; accepted: 0 <= begin < end <= " +
                    std::to_string(v.rows()));
  Node<T>& n = t.push("slice_rows", {x});
  n.i[0] = begin;
  n.value.resize(Shape{end - begin, v.cols()});
  n.value.mat() = v.mat().middleRows(begin, end - begin);
  n.backward = [](Tape<T>& t, Node<T>& n) {
    t.grad({n.in[0]}).mat().middleRows(n.i[0], n.value.rows()) += n.grad.mat();
  };
  return Var{t.size() - 1};
}

// y_i = x_{i, c_i}: (N, A) -> (N, 1), e.g. Q(s, a);  dx_{i, c_i} += dy_i
template <typename T>
Var gather(Tape<T>& t, Var x, std::span<const int> cols) {
  const TensorT<T>& v = t.value(x);
  ORTHORL_CHECK(v.rank() == 2 && int(cols.size()) == v.dim(0),
                "gather: " + std::to_string(cols.size()) + " indices for " + v.shape().str() +
                    "; accepted: one column index per row of a rank-2 input");
  Node<T>& n = t.push("gather", {x});
  n.value.resize(Shape{v.dim(0), 1});
  n.index.assign(cols.begin(), cols.end());
  for (int r = 0; r < v.dim(0); ++r) {
    ORTHORL_CHECK(cols[r] >= 0 && cols[r] < v.dim(1),
                  "gather: index " + std::to_string(cols[r]) + " in row " + std::to_string(r) +
                      " is outside [0, " + std::to_string(v.dim(1)) + ")");
    n.value[r] = v.data()[int64_t(r) * v.dim(1) + cols[r]];
  }
  n.backward = [](Tape<T>& t, Node<T>& n) {
    TensorT<T>& dx = t.grad({n.in[0]});
    const int a = dx.cols();
    for (int r = 0; r < int(n.index.size()); ++r) dx[int64_t(r) * a + n.index[r]] += n.grad[r];
  };
  return Var{t.size() - 1};
}

// y = x, with no gradient flowing back (target networks, detached baselines).
template <typename T>
Var stop_gradient(Tape<T>& t, Var x) {
  const TensorT<T>& v = t.value(x);
  Node<T>& n = t.push("stop_gradient", {x});
  n.requires_grad = false;
  n.value.resize(v.shape());
  n.value.array() = v.array();
  return Var{t.size() - 1};
}

#define ORTHORL_INSTANTIATE(T)                                        \
  template Var reshape<T>(Tape<T>&, Var, const Shape&);               \
  template Var flatten<T>(Tape<T>&, Var);                             \
  template Var permute<T>(Tape<T>&, Var, std::initializer_list<int>); \
  template Var concat<T>(Tape<T>&, Var, Var);                         \
  template Var slice_rows<T>(Tape<T>&, Var, int, int);                \
  template Var gather<T>(Tape<T>&, Var, std::span<const int>);        \
  template Var stop_gradient<T>(Tape<T>&, Var);
ORTHORL_INSTANTIATE(float)
ORTHORL_INSTANTIATE(double)

}  // namespace orthorl::autograd
