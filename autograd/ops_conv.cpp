// 2-D convolution by im2col of the whole batch and one GEMM per product.
// Shapes: x (N, C, H, W), w (O, C, KH, KW), bias (O), y (N, O, OH, OW),
// P = OH OW output positions, K = C KH KW patch length, R = N P patch rows (sample, position).
// aux holds the patches (R, K); index the input element of each (position, patch entry), -1 for
// padding; scratch holds y with positions as rows, yt (R, O), and in the backward dyt (R, O), the
// patches' gradient (R, K) and one partial weight and bias gradient (O K + O) per sample chunk.
#include "autograd/ops.hpp"
#include "tensor/gemm.hpp"

namespace orthorl::autograd {

namespace {

// Geometry of one convolution, packed into a node's integer attributes.
struct ConvGeom {
  int n, c, h, w, o, kh, kw, stride, pad, oh, ow;
  int p() const { return oh * ow; }
  int k() const { return c * kh * kw; }
  int64_t rows() const { return int64_t(n) * p(); }
  // Samples are cut into chunks by the size of one product alone, never by the thread count:
  // the weight gradient sums one partial per chunk, in chunk order.
  int chunks() const { return std::min(n, gemm_blocks(rows() * o * k())); }
  int chunk_samples() const { return (n + chunks() - 1) / chunks(); }
};

// For every output position and patch entry, the input element it reads, or -1 for padding.
template <typename F>
void for_each_tap(const ConvGeom& g, F&& f) {
  for (int oy = 0; oy < g.oh; ++oy)
    for (int ox = 0; ox < g.ow; ++ox)
      for (int ch = 0; ch < g.c; ++ch)
        for (int ky = 0; ky < g.kh; ++ky)
          for (int kx = 0; kx < g.kw; ++kx) {
            const int iy = oy * g.stride - g.pad + ky, ix = ox * g.stride - g.pad + kx;
            const bool inside = iy >= 0 && iy < g.h && ix >= 0 && ix < g.w;
            const int pos = oy * g.ow + ox, col = (ch * g.kh + ky) * g.kw + kx;
            f(pos, col, inside ? (ch * g.h + iy) * g.w + ix : -1);
          }
}

// f(s0, s1) for the samples [s0, s1) of every chunk, chunks on up to gemm_threads() threads.
template <typename F>
void for_each_chunk(const ConvGeom& g, F&& f) {
  const int per = g.chunk_samples();
  for_each_block(g.chunks(), [&](int b) { f(b * per, std::min(g.n, (b + 1) * per)); });
}

template <typename T>
Eigen::Map<const MatrixRM<T>> cmap(const T* data, int64_t rows, int64_t cols) {
  return Eigen::Map<const MatrixRM<T>>(data, rows, cols);
}

}  // namespace

// yt = patches W^T + bias (one product over all R rows), y_n = yt_n^T;  dyt_n = dy_n^T,
// dW += sum over chunks of dyt_c^T patches_c,  dbias += column sums of dyt,
// dpatches = dyt W, scattered back onto dx (col2im).
template <typename T>
Var conv2d(Tape<T>& t, Var x, Var w, Var bias, int stride, int padding) {
  const TensorT<T>& v = t.value(x);
  const TensorT<T>& k = t.value(w);
  ORTHORL_CHECK(v.rank() == 4 && k.rank() == 4 && v.dim(1) == k.dim(1),
                "conv2d: x " + v.shape().str() + " with w " + k.shape().str() +
                    "; accepted: x (N,C,H,W) and w (O,C,KH,KW) with equal C");
  ORTHORL_CHECK(stride >= 1 && padding >= 0, "conv2d: stride " + std::to_string(stride) +
                                                 ", padding " + std::to_string(padding) +
                                                 "; accepted: stride >= 1, padding >= 0");
  ConvGeom g{v.dim(0), v.dim(1), v.dim(2), v.dim(3), k.dim(0), k.dim(2), k.dim(3), stride,
             padding, 0, 0};
  g.oh = (g.h + 2 * padding - g.kh) / stride + 1;
  g.ow = (g.w + 2 * padding - g.kw) / stride + 1;
  ORTHORL_CHECK(g.oh >= 1 && g.ow >= 1, "conv2d: kernel " + k.shape().str() +
                                            " does not fit input " + v.shape().str());
  ORTHORL_CHECK(t.value(bias).numel() == g.o, "conv2d: bias " + t.value(bias).shape().str() +
                                                  "; accepted: " + std::to_string(g.o) +
                                                  " elements");
  Node<T>& n = t.push("conv2d", {x, w, bias});
  n.i = {g.kh, g.kw, stride, padding, g.oh, g.ow};
  n.value.resize(Shape{g.n, g.o, g.oh, g.ow});
  n.aux.resize(Shape{int(g.rows()), g.k()});
  n.scratch.resize(Shape{int(g.rows()), g.o});
  const int pk = g.p() * g.k(), chw = g.c * g.h * g.w, op = g.o * g.p();
  n.index.resize(size_t(pk));
  for_each_tap(g, [&](int pos, int col, int at) { n.index[size_t(pos) * g.k() + col] = at; });
  // im2col: row (sample, position), column (channel, ky, kx).
  const int* taps = n.index.data();
  for_each_chunk(g, [&](int s0, int s1) {
    for (int s = s0; s < s1; ++s) {
      const T* xs = v.data() + int64_t(s) * chw;
      T* ps = n.aux.data() + int64_t(s) * pk;
      for (int e = 0; e < pk; ++e) ps[e] = taps[e] >= 0 ? xs[taps[e]] : T(0);
    }
  });
  // yt (R, O) = patches (R, K) W^T (K, O) + bias, then y_s (O, P) = yt_s^T per sample.
  gemm<T>(cmap(n.aux.data(), g.rows(), g.k()), false, cmap(k.data(), g.o, g.k()), true,
          n.scratch.mat(), false, GemmEpilogue<T>{t.value(bias).data(), false});
  for_each_chunk(g, [&](int s0, int s1) {
    for (int s = s0; s < s1; ++s)
      Eigen::Map<MatrixRM<T>>(n.value.data() + int64_t(s) * op, g.o, g.p()) =
          cmap(n.scratch.data() + int64_t(s) * op, g.p(), g.o).transpose();
  });
  n.backward = [](Tape<T>& t, Node<T>& n) {
    const TensorT<T>& v = t.value({n.in[0]});
    const TensorT<T>& k = t.value({n.in[1]});
    const ConvGeom g{v.dim(0), v.dim(1), v.dim(2), v.dim(3), k.dim(0), n.i[0],
                     n.i[1],   n.i[2],   n.i[3],   n.i[4],   n.i[5]};
    const bool dx_wanted = t.requires_grad({n.in[0]}), dw_wanted = t.requires_grad({n.in[1]}),
               db_wanted = t.requires_grad({n.in[2]});
    const int64_t r = g.rows(), ok = int64_t(g.o) * g.k();
    const int pk = g.p() * g.k(), chw = g.c * g.h * g.w, op = g.o * g.p();
    // scratch: dyt (R, O), dpatches (R, K), then the chunks' partials (O K + O each).
    n.scratch.resize(Shape{int(r * g.o + r * g.k() + g.chunks() * (ok + g.o))});
    T* dyt = n.scratch.data();
    T* dpatches = dyt + r * g.o;
    T* partials = dpatches + r * g.k();
    for_each_chunk(g, [&](int s0, int s1) {
      // dyt_s (P, O) = dy_s^T; this chunk's dW (O, K) = dyt^T patches and dbias = sums of dyt.
      for (int s = s0; s < s1; ++s)
        Eigen::Map<MatrixRM<T>>(dyt + int64_t(s) * op, g.p(), g.o) =
            cmap(n.grad.data() + int64_t(s) * op, g.o, g.p()).transpose();
      const int64_t row0 = int64_t(s0) * g.p(), rows = int64_t(s1 - s0) * g.p();
      T* part = partials + (s0 / g.chunk_samples()) * (ok + g.o);
      const auto dy_chunk = cmap(dyt + row0 * g.o, rows, g.o);
      if (dw_wanted)
        gemm<T>(dy_chunk, true, cmap(n.aux.data() + row0 * g.k(), rows, g.k()), false,
                Eigen::Map<MatrixRM<T>>(part, g.o, g.k()), false);
      if (db_wanted)
        Eigen::Map<Eigen::Matrix<T, 1, Eigen::Dynamic>>(part + ok, g.o) = dy_chunk.colwise().sum();
    });
    // Partials summed in chunk order.
    T* dw = dw_wanted ? t.grad({n.in[1]}).data() : nullptr;
    T* db = db_wanted ? t.grad({n.in[2]}).data() : nullptr;
    for (int c = 0; c < g.chunks(); ++c) {
      const T* part = partials + c * (ok + g.o);
      for (int64_t e = 0; dw && e < ok; ++e) dw[e] += part[e];
      for (int e = 0; db && e < g.o; ++e) db[e] += part[ok + e];
    }
    if (!dx_wanted) return;
    // dpatches (R, K) = dyt (R, O) W (O, K), then col2im per sample.
    gemm<T>(cmap(dyt, r, g.o), false, cmap(k.data(), g.o, g.k()), false,
            Eigen::Map<MatrixRM<T>>(dpatches, r, g.k()), false);
    const int* taps = n.index.data();
    T* dx = t.grad({n.in[0]}).data();
    for_each_chunk(g, [&](int s0, int s1) {
      for (int s = s0; s < s1; ++s) {
        const T* dps = dpatches + int64_t(s) * pk;
        T* dxs = dx + int64_t(s) * chw;
        for (int e = 0; e < pk; ++e)
          if (taps[e] >= 0) dxs[taps[e]] += dps[e];
      }
    });
  };
  return Var{t.size() - 1};
}

template Var conv2d<float>(Tape<float>&, Var, Var, Var, int, int);
template Var conv2d<double>(Tape<double>&, Var, Var, Var, int, int);

}  // namespace orthorl::autograd
