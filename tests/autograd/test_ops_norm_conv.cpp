#include <cmath>
#include <type_traits>

#include "autograd/ops.hpp"
#include "grad_helpers.hpp"
#include "tensor/gemm.hpp"
#include "tensor/rng.hpp"

using namespace orthorl;
using namespace orthorl::autograd;
using orthorl::testing::check_gradient;
using orthorl::testing::random_tensor;
using V = std::vector<Var>;
using T64 = Tape<double>;

TEST_CASE("layer_norm gradient matches finite differences for x, gamma and beta") {
  const auto x = random_tensor(Shape{4, 6}, 41, -2, 2);
  const auto g = random_tensor(Shape{6}, 42, 0.5, 1.5), b = random_tensor(Shape{6}, 43);
  check_gradient([](T64& t, const V& v) { return layer_norm(t, v[0], v[1], v[2]); }, {x, g, b});
}

TEST_CASE("fused layer_norm equals the composed version") {
  const auto x = random_tensor(Shape{5, 7}, 44, -2, 2);
  const auto g = random_tensor(Shape{7}, 45, 0.5, 1.5), b = random_tensor(Shape{7}, 46);
  Tape<double> t;
  Var vx = t.leaf(x), vg = t.leaf(g), vb = t.leaf(b);
  Var fused = layer_norm(t, vx, vg, vb, 1e-5);
  // (x - mean) / sqrt(mean((x - mean)^2) + eps) * gamma + beta, from primitives.
  Var centred = sub(t, vx, mean(t, vx, 1));
  Var var = mean(t, square(t, centred), 1);
  Var composed = add(t, mul(t, div(t, centred, sqrt(t, add_scalar(t, var, 1e-5))), vg), vb);
  CHECK((t.value(fused).array() - t.value(composed).array()).abs().maxCoeff() < 1e-12);
}

TEST_CASE(
    "conv2d gradient matches finite differences with stride and padding, with and without relu") {
  struct Case {
    int n, c, h, w, o, k, stride, pad;
  };
  for (const Case& c :
       {Case{2, 2, 5, 5, 3, 3, 1, 0}, Case{1, 3, 6, 5, 2, 3, 2, 1}, Case{2, 1, 4, 4, 2, 2, 1, 1}}) {
    CAPTURE(c.stride);
    CAPTURE(c.pad);
    const auto x = random_tensor(Shape{c.n, c.c, c.h, c.w}, 51);
    const auto w = random_tensor(Shape{c.o, c.c, c.k, c.k}, 52);
    const auto b = random_tensor(Shape{c.o}, 53);
    const int s = c.stride, p = c.pad;
    for (bool relu : {false, true}) {
      CAPTURE(relu);
      check_gradient(
          [s, p, relu](T64& t, const V& v) { return conv2d(t, v[0], v[1], v[2], s, p, relu); },
          {x, w, b});
    }
  }
}

TEST_CASE("conv2d forward equals a direct loop") {
  const auto x = random_tensor(Shape{2, 2, 5, 4}, 54);
  const auto w = random_tensor(Shape{3, 2, 3, 3}, 55);
  const auto b = random_tensor(Shape{3}, 56);
  Tape<double> t;
  const int stride = 2, pad = 1;
  Var y = conv2d(t, t.leaf(x), t.leaf(w), t.leaf(b), stride, pad);
  const Tensor64& out = t.value(y);
  REQUIRE(out.shape() == Shape{2, 3, 3, 2});
  double worst = 0;
  for (int n = 0; n < 2; ++n)
    for (int o = 0; o < 3; ++o)
      for (int oy = 0; oy < 3; ++oy)
        for (int ox = 0; ox < 2; ++ox) {
          double acc = b[o];
          for (int c = 0; c < 2; ++c)
            for (int ky = 0; ky < 3; ++ky)
              for (int kx = 0; kx < 3; ++kx) {
                const int iy = oy * stride - pad + ky, ix = ox * stride - pad + kx;
                if (iy < 0 || iy >= 5 || ix < 0 || ix >= 4) continue;
                acc += w[((o * 2 + c) * 3 + ky) * 3 + kx] * x[((n * 2 + c) * 5 + iy) * 4 + ix];
              }
          worst = std::max(worst, std::abs(acc - out[((n * 3 + o) * 3 + oy) * 2 + ox]));
        }
  CHECK(worst < 1e-12);
}

TEST_CASE("conv2d over a batch cut into sample chunks equals a direct loop, forward and backward") {
  // 512 samples, padding 1: 51,200 patch rows, 3 chunks of 171, 171 and 170 samples.
  const int n = 512, c = 4, side = 10, o = 16, kk = 3, pad = 1;
  const auto x = random_tensor(Shape{n, c, side, side}, 57);
  const auto w = random_tensor(Shape{o, c, kk, kk}, 58);
  const auto b = random_tensor(Shape{o}, 59);
  const auto r = random_tensor(Shape{n, o, side, side}, 60);
  REQUIRE(gemm_blocks(int64_t(n) * side * side * o * c * kk * kk) == 3);
  Tensor64 dx(x.shape()), dw(w.shape()), db(b.shape());
  Tape<double> t;
  Var y = conv2d(t, t.leaf(x, &dx), t.leaf(w, &dw), t.leaf(b, &db), 1, pad);
  t.backward(y, r);
  // The loop: y = b + sum w x over the taps inside; dx, dw, db from the seed r = dL/dy.
  Tensor64 ey(r.shape()), ex(x.shape()), ew(w.shape()), eb(b.shape());
  for (int s = 0; s < n; ++s)
    for (int f = 0; f < o; ++f)
      for (int oy = 0; oy < side; ++oy)
        for (int ox = 0; ox < side; ++ox) {
          const int64_t at = ((int64_t(s) * o + f) * side + oy) * side + ox;
          double acc = b[f];
          for (int ch = 0; ch < c; ++ch)
            for (int ky = 0; ky < kk; ++ky)
              for (int kx = 0; kx < kk; ++kx) {
                const int iy = oy - pad + ky, ix = ox - pad + kx;
                if (iy < 0 || iy >= side || ix < 0 || ix >= side) continue;
                const int64_t xi = ((int64_t(s) * c + ch) * side + iy) * side + ix;
                const int wi = ((f * c + ch) * kk + ky) * kk + kx;
                acc += w[wi] * x[xi];
                ex[xi] += r[at] * w[wi];
                ew[wi] += r[at] * x[xi];
              }
          ey[at] = acc;
          eb[f] += r[at];
        }
  auto worst = [](const Tensor64& a, const Tensor64& e) {
    return (a.array() - e.array()).abs().maxCoeff() / (1 + e.array().abs().maxCoeff());
  };
  CHECK(worst(t.value(y), ey) < 1e-12);
  CHECK(worst(dx, ex) < 1e-12);
  CHECK(worst(dw, ew) < 1e-12);
  CHECK(worst(db, eb) < 1e-12);
  CHECK(ew.array().abs().maxCoeff() > 1);
}

TEST_CASE(
    "float conv2d with output rows of 8 pixels (the direct path) equals a loop, bit for bit") {
  // The direct path's contract: each y is the bias plus w x tap by tap in (channel, ky, kx)
  // order in fused multiply-adds; each dW (dbias) lane sums dy x (dy) over a chunk's samples,
  // then its rows, in fused multiply-adds (additions); a chunk's 8 lanes are added in order, and
  // the chunks in order. Cases: 16 filters over 4 channels (the MinAtar encoder: whole blocks
  // of every kernel), 13 over 3 (filter remainders), and 16 over 2 channels of 11 x 9 images
  // with a 3 x 2 kernel (9 output rows and 12 taps: row and tap remainders).
  struct Case {
    int o, c, h, w, kh, kw;
  };
  for (const Case& k :
       {Case{16, 4, 10, 10, 3, 3}, Case{13, 3, 10, 10, 3, 3}, Case{16, 2, 11, 9, 3, 2}}) {
    CAPTURE(k.o);
    CAPTURE(k.c);
    const int n = 1024, oh = k.h - k.kh + 1, ow = k.w - k.kw + 1, taps = k.c * k.kh * k.kw;
    REQUIRE(ow == 8);
    Rng rng(62);
    Tensor x(Shape{n, k.c, k.h, k.w}), w(Shape{k.o, k.c, k.kh, k.kw}), b(Shape{k.o}),
        r(Shape{n, k.o, oh, ow});
    for (Tensor* v : {&x, &w, &b, &r})
      for (int64_t i = 0; i < v->numel(); ++i) (*v)[i] = float(rng.uniform(-1, 1));
    Tensor dw(w.shape()), db(b.shape());
    Tape<float> t;
    Var y = conv2d(t, t.leaf(x), t.leaf(w, &dw), t.leaf(b, &db));
    t.backward(y, r);
    auto xat = [&](int s, int tap, int oy, int ox) {
      const int ch = tap / (k.kh * k.kw), ky = tap / k.kw % k.kh, kx = tap % k.kw;
      return x[((int64_t(s) * k.c + ch) * k.h + oy + ky) * k.w + ox + kx];
    };
    auto rat = [&](int s, int f, int oy, int ox) {
      return r[((int64_t(s) * k.o + f) * oh + oy) * ow + ox];
    };
    // y, and in float64 its sum, dW and dbias for the scale of the rounding.
    Tensor ey(r.shape());
    Tensor64 ey64(r.shape()), ew64(w.shape()), eb64(b.shape());
    for (int s = 0; s < n; ++s)
      for (int f = 0; f < k.o; ++f)
        for (int oy = 0; oy < oh; ++oy)
          for (int ox = 0; ox < ow; ++ox) {
            float acc = b[f];
            double acc64 = b[f];
            for (int tap = 0; tap < taps; ++tap) {
              acc = std::fma(w[f * taps + tap], xat(s, tap, oy, ox), acc);
              acc64 += double(w[f * taps + tap]) * xat(s, tap, oy, ox);
              ew64[f * taps + tap] += double(rat(s, f, oy, ox)) * xat(s, tap, oy, ox);
            }
            const int64_t at = ((int64_t(s) * k.o + f) * oh + oy) * ow + ox;
            ey[at] = acc;
            ey64[at] = acc64;
            eb64[f] += rat(s, f, oy, ox);
          }
    CHECK(t.value(y).identical(ey));
    // dW and dbias over the chunks the conv cuts the batch into (they depend on the shape only).
    const int chunks = std::min<int>(n, gemm_blocks(int64_t(n) * oh * ow * k.o * taps));
    const int per = (n + chunks - 1) / chunks;
    Tensor ew(w.shape()), eb(b.shape());
    for (int f = 0; f < k.o; ++f)
      for (int tap = -1; tap < taps; ++tap) {  // tap -1: the bias
        float total = 0;
        for (int s0 = 0; s0 < n; s0 += per) {
          float lanes[8] = {};
          for (int s = s0; s < std::min(n, s0 + per); ++s)
            for (int oy = 0; oy < oh; ++oy)
              for (int ox = 0; ox < ow; ++ox)
                lanes[ox] = tap < 0 ? lanes[ox] + rat(s, f, oy, ox)
                                    : std::fma(rat(s, f, oy, ox), xat(s, tap, oy, ox), lanes[ox]);
          float sum = 0;
          for (float l : lanes) sum += l;
          total += sum;
        }
        (tap < 0 ? eb[f] : ew[f * taps + tap]) = total;
      }
    CHECK(dw.identical(ew));
    CHECK(db.identical(eb));
    // And the sums are the convolution's: relative to their scale (taps terms for y, n P for dW
    // and dbias), float32 is within 1e-6 of float64.
    auto worst = [](const Tensor& a, const Tensor64& e, double scale) {
      double m = 0;
      for (int64_t i = 0; i < e.numel(); ++i) m = std::max(m, std::abs(a[i] - e[i]) / scale);
      return m;
    };
    CHECK(worst(t.value(y), ey64, taps) < 1e-6);
    CHECK(worst(dw, ew64, n * oh * ow) < 1e-6);
    CHECK(worst(db, eb64, n * oh * ow) < 1e-6);
    CHECK(ew64.array().abs().maxCoeff() > 10);
  }
}

TEST_CASE("conv2d gives the same bits at 1 and 2 threads, forward and backward") {
  const int n = 1024, c = 4, side = 10, o = 16;
  Rng rng(61);
  Tensor x(Shape{n, c, side, side}), w(Shape{o, c, 3, 3}), b(Shape{o}), r(Shape{n, o, 8, 8});
  for (Tensor* v : {&x, &w, &b, &r})
    for (int64_t i = 0; i < v->numel(); ++i) (*v)[i] = float(rng.uniform(-1, 1));
  // With a gradient for x (the GEMM path) and without (the direct path on AVX2 and AVX-512).
  for (bool input_grad : {true, false}) {
    CAPTURE(input_grad);
    std::vector<Tensor> out;
    for (int threads : {1, 2}) {
      const GemmThreadsScope scope(threads);
      Tensor dx(x.shape()), dw(w.shape()), db(b.shape());
      Tape<float> t;
      Var y = conv2d(t, t.leaf(x, input_grad ? &dx : nullptr), t.leaf(w, &dw), t.leaf(b, &db));
      t.backward(y, r);
      const Tensor* parts[] = {&t.value(y), &dx, &dw, &db};
      for (const Tensor* v : parts) out.push_back(*v);
    }
    for (size_t i = 0; i < 4; ++i) {
      CAPTURE(i);
      CHECK(out[i].identical(out[i + 4]));
    }
  }
}

TEST_CASE("conv2d with relu equals relu(conv2d), bit for bit, on both paths") {
  // Float without an input gradient (the direct path where it fits: the MinAtar encoder, then
  // filter, row and tap remainders), with one (the GEMM path), and double with stride and
  // padding. About half the outputs are clamped, so the mask of dy is exercised.
  struct Case {
    int o, c, h, w, kh, kw, stride, pad;
    bool input_grad;
  };
  auto run = [](const Case& k, auto zero, bool fused) {
    using TensorType = std::conditional_t<std::is_same_v<decltype(zero), float>, Tensor, Tensor64>;
    const int n = 96, oh = (k.h + 2 * k.pad - k.kh) / k.stride + 1;
    const int ow = (k.w + 2 * k.pad - k.kw) / k.stride + 1;
    Rng rng(64);
    TensorType x(Shape{n, k.c, k.h, k.w}), w(Shape{k.o, k.c, k.kh, k.kw}), b(Shape{k.o}),
        r(Shape{n, k.o, oh, ow});
    for (TensorType* v : {&x, &w, &b, &r})
      for (int64_t i = 0; i < v->numel(); ++i) (*v)[i] = decltype(zero)(rng.uniform(-1, 1));
    TensorType dx(x.shape()), dw(w.shape()), db(b.shape());
    Tape<decltype(zero)> t;
    Var xv = t.leaf(x, k.input_grad ? &dx : nullptr), wv = t.leaf(w, &dw), bv = t.leaf(b, &db);
    Var y = fused ? conv2d(t, xv, wv, bv, k.stride, k.pad, true)
                  : relu(t, conv2d(t, xv, wv, bv, k.stride, k.pad));
    t.backward(y, r);
    return std::vector<TensorType>{t.value(y), dx, dw, db};
  };
  for (const Case& k :
       {Case{16, 4, 10, 10, 3, 3, 1, 0, false}, Case{13, 3, 10, 10, 3, 3, 1, 0, false},
        Case{16, 2, 11, 9, 3, 2, 1, 0, false}, Case{16, 4, 10, 10, 3, 3, 1, 0, true}}) {
    CAPTURE(k.o);
    CAPTURE(k.input_grad);
    const auto fused = run(k, 0.0f, true), composed = run(k, 0.0f, false);
    for (size_t i = 0; i < fused.size(); ++i) CHECK(fused[i].identical(composed[i]));
    const int clamped = int((fused[0].array() == 0.0f).count());
    CHECK(clamped > fused[0].numel() / 4);
    CHECK(clamped < fused[0].numel() * 3 / 4);
  }
  const Case k64{5, 2, 7, 6, 3, 2, 2, 1, true};
  const auto fused = run(k64, 0.0, true), composed = run(k64, 0.0, false);
  for (size_t i = 0; i < fused.size(); ++i) CHECK(fused[i].identical(composed[i]));
}

TEST_CASE("conv2d rejects mismatched channels and oversized kernels") {
  Tape<float> t;
  Tensor x(Shape{1, 2, 3, 3}), w(Shape{4, 3, 3, 3}), w2(Shape{4, 2, 5, 5}), b(Shape{4});
  CHECK_THROWS_WITH_AS(conv2d(t, t.leaf(x), t.leaf(w), t.leaf(b)), doctest::Contains("equal C"),
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(conv2d(t, t.leaf(x), t.leaf(w2), t.leaf(b)),
                       doctest::Contains("does not fit"), std::invalid_argument);
}
