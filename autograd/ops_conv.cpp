// 2-D convolution by im2col and one GEMM per sample.
// Shapes: x (N, C, H, W), w (O, C, KH, KW), bias (O), y (N, O, OH, OW),
// P = OH OW output positions, K = C KH KW patch length; aux holds the patches (N P, K).
#include "autograd/ops.hpp"

namespace orthorl::autograd {

namespace {

// Geometry of one convolution, packed into a node's integer attributes.
struct ConvGeom {
  int n, c, h, w, o, kh, kw, stride, pad, oh, ow;
  int p() const { return oh * ow; }
  int k() const { return c * kh * kw; }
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

}  // namespace

// y_n = W (O, K) patches_n^T (K, P) + bias;  dW += sum_n dy_n patches_n,  dbias += sum dy,
// dpatches_n = dy_n^T W, scattered back onto dx (col2im).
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
  n.aux.resize(Shape{g.n * g.p(), g.k()});
  // im2col: row (sample, position), column (channel, ky, kx).
  for (int s = 0; s < g.n; ++s) {
    const T* xs = v.data() + int64_t(s) * g.c * g.h * g.w;
    T* ps = n.aux.data() + int64_t(s) * g.p() * g.k();
    for_each_tap(g, [&](int pos, int col, int at) {
      ps[int64_t(pos) * g.k() + col] = at >= 0 ? xs[at] : T(0);
    });
  }
  using Mat = MatrixRM<T>;
  const Eigen::Map<const Mat> wm(k.data(), g.o, g.k());
  const auto bm = t.value(bias).array();
  for (int s = 0; s < g.n; ++s) {
    Eigen::Map<Mat> ys(n.value.data() + int64_t(s) * g.o * g.p(), g.o, g.p());
    const Eigen::Map<const Mat> ps(n.aux.data() + int64_t(s) * g.p() * g.k(), g.p(), g.k());
    ys.noalias() = wm * ps.transpose();
    ys.colwise() += bm.matrix().reshaped();
  }
  n.backward = [](Tape<T>& t, Node<T>& n) {
    const TensorT<T>& v = t.value({n.in[0]});
    const TensorT<T>& k = t.value({n.in[1]});
    const ConvGeom g{v.dim(0), v.dim(1), v.dim(2), v.dim(3), k.dim(0), n.i[0],
                     n.i[1],   n.i[2],   n.i[3],   n.i[4],   n.i[5]};
    using Mat = MatrixRM<T>;
    const Eigen::Map<const Mat> wm(k.data(), g.o, g.k());
    n.scratch.resize(Shape{g.p(), g.k()});
    Eigen::Map<Mat> dp(n.scratch.data(), g.p(), g.k());
    for (int s = 0; s < g.n; ++s) {
      const Eigen::Map<const Mat> dy(n.grad.data() + int64_t(s) * g.o * g.p(), g.o, g.p());
      const Eigen::Map<const Mat> ps(n.aux.data() + int64_t(s) * g.p() * g.k(), g.p(), g.k());
      if (t.requires_grad({n.in[1]})) {
        Eigen::Map<Mat> dw(t.grad({n.in[1]}).data(), g.o, g.k());
        dw.noalias() += dy * ps;
      }
      if (t.requires_grad({n.in[2]})) t.grad({n.in[2]}).mat().reshaped() += dy.rowwise().sum();
      if (t.requires_grad({n.in[0]})) {
        dp.noalias() = dy.transpose() * wm;
        T* dxs = t.grad({n.in[0]}).data() + int64_t(s) * g.c * g.h * g.w;
        for_each_tap(g, [&](int pos, int col, int at) {
          if (at >= 0) dxs[at] += dp(pos, col);
        });
      }
    }
  };
  return Var{t.size() - 1};
}

template Var conv2d<float>(Tape<float>&, Var, Var, Var, int, int);
template Var conv2d<double>(Tape<double>&, Var, Var, Var, int, int);

}  // namespace orthorl::autograd
