// 2-D convolution, two ways with one contract.
// Shapes: x (N, C, H, W), w (O, C, KH, KW), bias (O), y (N, O, OH, OW),
// P = OH OW output positions, K = C KH KW patch length (taps), R = N P patch rows.
//
// Direct (float, stride 1, no padding, output rows of 8 pixels, x without gradient: the MinAtar
// encoder's 10 x 10 images and 3 x 3 kernel in an agent): one AVX2 vector is one output row, so
// y and dW are summed in registers straight from x and dy, with no patch matrix and no packing.
// On AVX-512 one vector holds the same row for two filters (lanes 0-7 and 8-15), so that a tap
// loads x once for twice the multiply-adds; each lane adds the same terms in the same order as
// on AVX2, so the bits are those of the AVX2 path. aux holds w packed per block of filters (and
// on AVX-512, before that, per filter pair with each weight across its 8 lanes); scratch, per
// sample chunk, the 8 lanes of every partial dW and dbias (O K + O vectors).
//
// GEMM (every other case): im2col of the whole batch and one product per GEMM. aux holds the
// patches (R, K); index the input element of each (position, tap), -1 for padding; scratch
// holds yt (R, O) (y with positions as rows), and in the backward dyt (R, O), the patches'
// gradient (R, K) and one partial dW and dbias (O K + O) per sample chunk.
//
// Both sum dW and dbias per sample chunk and add the chunks in order; the chunks depend on the
// shapes alone, so the bits do not depend on the thread count. With relu, y is clamped before it
// is stored and dy masked where y = 0 as it is loaded: the bits of relu(conv2d) composed.
#include <type_traits>

#include "autograd/ops.hpp"
#include "tensor/gemm.hpp"

#if defined(__AVX2__) && defined(__FMA__)
#include <immintrin.h>
#define ORTHORL_CONV_DIRECT 1
#if defined(__AVX512F__) && defined(__AVX512DQ__)
#define ORTHORL_CONV_DIRECT512 1
#endif
#endif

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

#if ORTHORL_CONV_DIRECT

constexpr int kLanes = 8;  // floats of an AVX2 vector: the pixels of one output row

bool direct_fits(const ConvGeom& g) { return g.stride == 1 && g.pad == 0 && g.ow == kLanes; }

constexpr int kFb = 4;     // filters per register block, forward and dW
constexpr int kRows = 2;   // output rows per forward block: 8 accumulators, 4 + 2 loads a tap
constexpr int kDwFb = 2;   // filters per dW block
constexpr int kTaps = 6;   // taps per dW block: 12 accumulators, 2 + 6 loads a row
constexpr int kGroup = 32;  // samples a dW block runs over before its accumulators go back

template <int V>
using Const = std::integral_constant<int, V>;

// f(Const<FB>, o0) for blocks of kFb filters over [begin, end), then one block of the rest.
template <typename F>
void for_each_filter_block(int begin, int end, F&& f) {
  int o0 = begin;
  for (; o0 + kFb <= end; o0 += kFb) f(Const<kFb>{}, o0);
  if (end - o0 == 1) f(Const<1>{}, o0);
  if (end - o0 == 2) f(Const<2>{}, o0);
  if (end - o0 == 3) f(Const<3>{}, o0);
}

#if ORTHORL_CONV_DIRECT512
// Lanes 0-7 from lo, 8-15 from hi: the rows of two filters in one vector.
__m512 halves(__m256 lo, __m256 hi) {
  return _mm512_insertf32x8(_mm512_castps256_ps512(lo), hi, 1);
}
// The 8 floats at lo and the 8 at hi as one vector, and back.
__m512 load_halves(const float* lo, const float* hi) {
  return halves(_mm256_loadu_ps(lo), _mm256_loadu_ps(hi));
}
void store_halves(float* lo, float* hi, __m512 v) {
  _mm256_storeu_ps(lo, _mm512_extractf32x8_ps(v, 0));
  _mm256_storeu_ps(hi, _mm512_extractf32x8_ps(v, 1));
}

constexpr int kPairs = 4;    // filter pairs per forward block (8 filters)
constexpr int kRows512 = 4;  // output rows per forward block: 16 accumulators, 4 + 4 loads a tap
constexpr int kDwPairs = 2;  // filter pairs per dW block (4 filters)
constexpr int kTaps512 = 9;  // taps per dW block: 18 accumulators, 4 + 9 loads a row
// The filters the AVX-512 kernels take, forward and dW: whole blocks; the rest go to AVX2's.
int forward512_filters(const ConvGeom& g) { return g.o / (2 * kPairs) * (2 * kPairs); }
int dw512_filters(const ConvGeom& g) { return g.o / (2 * kDwPairs) * (2 * kDwPairs); }
#else
int forward512_filters(const ConvGeom&) { return 0; }
#endif

// Floats of aux: w per block of kFb filters (O K), then the AVX-512 blocks' pairs (16 a tap).
int64_t packed_floats(const ConvGeom& g) {
  return int64_t(g.o) * g.k() + int64_t(forward512_filters(g)) * g.k() * kLanes;
}

// w (O, K) packed per block of kFb filters as (K, FB): wp[o0 K + tap FB + f] = w[o0 + f][tap];
// then, from wp + O K, per pair of filters (2q, 2q + 1) of the AVX-512 blocks, (K, 16):
// lanes 0-7 hold w[2q][tap] and lanes 8-15 w[2q + 1][tap].
void pack_filters(const ConvGeom& g, const float* w, float* wp) {
  const int kk = g.k();
  for_each_filter_block(0, g.o, [&](auto fb, int o0) {
    for (int tap = 0; tap < kk; ++tap)
      for (int f = 0; f < fb(); ++f) wp[o0 * kk + tap * fb() + f] = w[(o0 + f) * kk + tap];
  });
  float* pairs = wp + int64_t(g.o) * kk;
  for (int q = 0; q < forward512_filters(g) / 2; ++q)
    for (int tap = 0; tap < kk; ++tap)
      for (int l = 0; l < 2 * kLanes; ++l)
        pairs[(int64_t(q) * kk + tap) * 2 * kLanes + l] = w[(2 * q + l / kLanes) * kk + tap];
}

// Rows [oy, oy + RB) of one sample's y, filters [o0, o0 + FB): RB x FB vectors of 8 pixels start
// at the bias and add w[f][tap] x[row + tap] over the taps in order (tap_at: offsets into x).
template <int FB, int RB>
void direct_forward(const ConvGeom& g, const float* xs, const float* wp, const float* bias,
                    const int* tap_at, bool relu, float* ys, int o0, int oy) {
  const int kk = g.k();
  const float* wb = wp + o0 * kk;
  __m256 acc[RB][FB];
  for (int r = 0; r < RB; ++r)
    for (int f = 0; f < FB; ++f) acc[r][f] = _mm256_set1_ps(bias[o0 + f]);
  const float* x0 = xs + oy * g.w;
  for (int tap = 0; tap < kk; ++tap, wb += FB) {
    __m256 xv[RB];
    for (int r = 0; r < RB; ++r) xv[r] = _mm256_loadu_ps(x0 + tap_at[tap] + r * g.w);
    for (int f = 0; f < FB; ++f) {
      const __m256 wv = _mm256_broadcast_ss(wb + f);
      for (int r = 0; r < RB; ++r) acc[r][f] = _mm256_fmadd_ps(wv, xv[r], acc[r][f]);
    }
  }
  for (int r = 0; r < RB; ++r)
    for (int f = 0; f < FB; ++f) {
      if (relu) acc[r][f] = _mm256_max_ps(acc[r][f], _mm256_setzero_ps());
      _mm256_storeu_ps(ys + ((o0 + f) * g.oh + oy + r) * kLanes, acc[r][f]);
    }
}

#if ORTHORL_CONV_DIRECT512
// Rows [oy, oy + RB) of one sample's y, the kPairs filter pairs from o0 (pairs: their packed
// weights): as direct_forward, a vector holding the row for filters 2q and 2q + 1.
template <int RB>
void direct_forward512(const ConvGeom& g, const float* xs, const float* pairs, const float* bias,
                       const int* tap_at, bool relu, float* ys, int o0, int oy) {
  const int kk = g.k();
  const float* wb = pairs + int64_t(o0 / 2) * kk * 2 * kLanes;
  __m512 acc[RB][kPairs];
  for (int q = 0; q < kPairs; ++q) {
    const __m512 b = halves(_mm256_set1_ps(bias[o0 + 2 * q]), _mm256_set1_ps(bias[o0 + 2 * q + 1]));
    for (int r = 0; r < RB; ++r) acc[r][q] = b;
  }
  const float* x0 = xs + oy * g.w;
  for (int tap = 0; tap < kk; ++tap) {
    __m512 xv[RB];
    for (int r = 0; r < RB; ++r)
      xv[r] = _mm512_broadcast_f32x8(_mm256_loadu_ps(x0 + tap_at[tap] + r * g.w));
    for (int q = 0; q < kPairs; ++q) {
      __m512 wv = _mm512_loadu_ps(wb + (int64_t(q) * kk + tap) * 2 * kLanes);
      // In a register, as x in the AVX2 dW: as a memory operand it would be loaded RB times.
      __asm__("" : "+v"(wv));
      for (int r = 0; r < RB; ++r) acc[r][q] = _mm512_fmadd_ps(wv, xv[r], acc[r][q]);
    }
  }
  for (int r = 0; r < RB; ++r)
    for (int q = 0; q < kPairs; ++q) {
      const int f = o0 + 2 * q;
      const __m512 y = relu ? _mm512_max_ps(acc[r][q], _mm512_setzero_ps()) : acc[r][q];
      store_halves(ys + (f * g.oh + oy + r) * kLanes, ys + ((f + 1) * g.oh + oy + r) * kLanes, y);
    }
}
#endif

// One sample's y: on AVX-512 the blocks of 2 kPairs filters over the rows in fours, then the
// last rows; every other filter in blocks of kFb over the rows in pairs, then the last row.
void direct_forward_sample(const ConvGeom& g, const float* xs, const float* wp, const float* bias,
                           const int* tap_at, bool relu, float* ys) {
  const int o512 = forward512_filters(g);
#if ORTHORL_CONV_DIRECT512
  const float* pairs = wp + int64_t(g.o) * g.k();
  for (int o0 = 0; o0 < o512; o0 += 2 * kPairs) {
    int oy = 0;
    for (; oy + kRows512 <= g.oh; oy += kRows512)
      direct_forward512<kRows512>(g, xs, pairs, bias, tap_at, relu, ys, o0, oy);
    for (; oy < g.oh; ++oy) direct_forward512<1>(g, xs, pairs, bias, tap_at, relu, ys, o0, oy);
  }
#endif
  for_each_filter_block(o512, g.o, [&](auto fb, int o0) {
    int oy = 0;
    for (; oy + kRows <= g.oh; oy += kRows)
      direct_forward<fb(), kRows>(g, xs, wp, bias, tap_at, relu, ys, o0, oy);
    if (oy < g.oh) direct_forward<fb(), 1>(g, xs, wp, bias, tap_at, relu, ys, o0, oy);
  });
}

// The 8 floats of dy at e, zeroed where relu clamped y to 0 (y null: no relu), as relu's
// backward selects them.
__m256 load_dy(const float* dy, const float* y, int64_t e) {
  const __m256 d = _mm256_loadu_ps(dy + e);
  if (!y) return d;
  return _mm256_and_ps(d, _mm256_cmp_ps(_mm256_loadu_ps(y + e), _mm256_setzero_ps(), _CMP_GT_OQ));
}

// dW lanes of samples [s0, s1) (consecutive dy and x), filters [o0, o0 + FB), taps
// [t0, t0 + TB): lanes[f][t] += dy[s][f][row] x[s][row + tap] over the samples, then the rows.
template <int FB, int TB>
void direct_weight_grad(const ConvGeom& g, const float* dy, const float* y, const float* x,
                        const int* tap_at, int count, int o0, int t0, float* lanes) {
  const int kk = g.k(), chw = g.c * g.h * g.w, op = g.o * g.p();
  __m256 acc[FB][TB];
  for (int f = 0; f < FB; ++f)
    for (int t = 0; t < TB; ++t)
      acc[f][t] = _mm256_loadu_ps(lanes + (int64_t(o0 + f) * kk + t0 + t) * kLanes);
  for (int s = 0; s < count; ++s) {
    const int64_t e0 = int64_t(s) * op + o0 * g.oh * kLanes;
    const float* xs[TB];
    for (int t = 0; t < TB; ++t) xs[t] = x + int64_t(s) * chw + tap_at[t0 + t];
    for (int oy = 0; oy < g.oh; ++oy) {
      __m256 d[FB];
      for (int f = 0; f < FB; ++f) d[f] = load_dy(dy, y, e0 + (f * g.oh + oy) * kLanes);
      for (int t = 0; t < TB; ++t) {
        __m256 xv = _mm256_loadu_ps(xs[t] + oy * g.w);
        // Kept in a register: folded into each FMA as a memory operand, x would be loaded FB
        // times, and the loads, not the FMAs, would bound the loop.
        __asm__("" : "+x"(xv));
        for (int f = 0; f < FB; ++f) acc[f][t] = _mm256_fmadd_ps(d[f], xv, acc[f][t]);
      }
    }
  }
  for (int f = 0; f < FB; ++f)
    for (int t = 0; t < TB; ++t)
      _mm256_storeu_ps(lanes + (int64_t(o0 + f) * kk + t0 + t) * kLanes, acc[f][t]);
}

#if ORTHORL_CONV_DIRECT512
// dW lanes as direct_weight_grad, for the kDwPairs filter pairs from o0 and the kTaps512 taps
// from t0: a vector holds the lanes of filters 2q and 2q + 1 at one tap.
void direct_weight_grad512(const ConvGeom& g, const float* dy, const float* y, const float* x,
                           const int* tap_at, int count, int o0, int t0, float* lanes) {
  const int kk = g.k(), chw = g.c * g.h * g.w, op = g.o * g.p();
  auto lane = [&](int f, int t) { return lanes + (int64_t(f) * kk + t0 + t) * kLanes; };
  __m512 acc[kDwPairs][kTaps512];
  for (int q = 0; q < kDwPairs; ++q)
    for (int t = 0; t < kTaps512; ++t)
      acc[q][t] = load_halves(lane(o0 + 2 * q, t), lane(o0 + 2 * q + 1, t));
  for (int s = 0; s < count; ++s) {
    const int64_t e0 = int64_t(s) * op + o0 * g.oh * kLanes;
    const float* xs = x + int64_t(s) * chw;
    for (int oy = 0; oy < g.oh; ++oy) {
      __m512 d[kDwPairs];
      for (int q = 0; q < kDwPairs; ++q)
        d[q] = halves(load_dy(dy, y, e0 + (2 * q * g.oh + oy) * kLanes),
                      load_dy(dy, y, e0 + ((2 * q + 1) * g.oh + oy) * kLanes));
      for (int t = 0; t < kTaps512; ++t) {
        const __m512 xv = _mm512_broadcast_f32x8(_mm256_loadu_ps(xs + tap_at[t0 + t] + oy * g.w));
        for (int q = 0; q < kDwPairs; ++q) acc[q][t] = _mm512_fmadd_ps(d[q], xv, acc[q][t]);
      }
    }
  }
  for (int q = 0; q < kDwPairs; ++q)
    for (int t = 0; t < kTaps512; ++t) {
      store_halves(lane(o0 + 2 * q, t), lane(o0 + 2 * q + 1, t), acc[q][t]);
    }
}

// A 3 x 3 kernel (the MinAtar encoder's) has its dW summed a channel, 9 taps, at a time.
constexpr int kSide3 = 3;
bool rows3_fit(const ConvGeom& g) { return g.kh == kSide3 && g.kw == kSide3 && g.oh >= 2; }

// dW lanes as direct_weight_grad512, for the kDwPairs filter pairs from o0 at the 9 taps of
// channel ch of a 3 x 3 kernel, walking the input rows instead of the output rows: row r of x at
// offset kx serves tap (ky, kx) of output row r - ky, so it is loaded once, not once per tap it
// serves, and the dy of the last three output rows stays in registers. Each lane still adds its
// samples, then its output rows, in order. With Bias, the pairs' dbias lanes add the same dy.
template <bool Bias>
void direct_weight_grad3x3(const ConvGeom& g, const float* dy, const float* y, const float* x,
                           int count, int o0, int ch, float* lanes) {
  constexpr int kT = kSide3 * kSide3;
  const int kk = g.k(), chw = g.c * g.h * g.w, op = g.o * g.p();
  auto lane = [&](int f, int t) { return lanes + (int64_t(f) * kk + ch * kT + t) * kLanes; };
  auto bias_lane = [&](int f) { return lanes + (int64_t(g.o) * kk + f) * kLanes; };
  __m512 acc[kDwPairs][kT], bias_acc[kDwPairs];
  for (int q = 0; q < kDwPairs; ++q) {
    for (int t = 0; t < kT; ++t)
      acc[q][t] = load_halves(lane(o0 + 2 * q, t), lane(o0 + 2 * q + 1, t));
    if (Bias) bias_acc[q] = load_halves(bias_lane(o0 + 2 * q), bias_lane(o0 + 2 * q + 1));
  }
  __m512 d[kSide3][kDwPairs] = {};  // d[ky]: the pairs' dy at output row r - ky
  for (int s = 0; s < count; ++s) {
    const int64_t e0 = int64_t(s) * op + o0 * g.oh * kLanes;
    const float* xc = x + int64_t(s) * chw + ch * g.h * g.w;
    // Input row r, where the taps ky in [ky0, ky1] have an output row; ky0 = 0: row r's dy enters
    // the window.
    auto row = [&](auto ky0, auto ky1, int r) {
      for (int q = 0; q < kDwPairs; ++q) {
        d[2][q] = d[1][q];
        d[1][q] = d[0][q];
      }
      if constexpr (ky0() == 0) {
        for (int q = 0; q < kDwPairs; ++q) {
          const int64_t e = e0 + (2 * q * g.oh + r) * kLanes;
          d[0][q] = halves(load_dy(dy, y, e), load_dy(dy, y, e + g.oh * kLanes));
          if (Bias) bias_acc[q] = _mm512_add_ps(bias_acc[q], d[0][q]);
        }
      }
      for (int kx = 0; kx < kSide3; ++kx) {
        const __m512 xv = _mm512_broadcast_f32x8(_mm256_loadu_ps(xc + r * g.w + kx));
        for (int ky = ky0(); ky <= ky1(); ++ky)
          for (int q = 0; q < kDwPairs; ++q)
            acc[q][ky * kSide3 + kx] = _mm512_fmadd_ps(d[ky][q], xv, acc[q][ky * kSide3 + kx]);
      }
    };
    row(Const<0>{}, Const<0>{}, 0);
    row(Const<0>{}, Const<1>{}, 1);
    for (int r = 2; r < g.oh; ++r) row(Const<0>{}, Const<2>{}, r);
    row(Const<1>{}, Const<2>{}, g.oh);
    row(Const<2>{}, Const<2>{}, g.oh + 1);
  }
  for (int q = 0; q < kDwPairs; ++q) {
    for (int t = 0; t < kT; ++t) {
      store_halves(lane(o0 + 2 * q, t), lane(o0 + 2 * q + 1, t), acc[q][t]);
    }
    if (Bias) {
      store_halves(bias_lane(o0 + 2 * q), bias_lane(o0 + 2 * q + 1), bias_acc[q]);
    }
  }
}
#endif

// dW lanes of up to kGroup consecutive samples: on AVX-512 the blocks of 2 kDwPairs filters,
// by channel for a 3 x 3 kernel (with bias, their dbias lanes too), else by kTaps512 taps and
// their remaining taps on AVX2; then blocks of kDwFb filters x kTaps taps, the remaining taps
// one at a time, then the last filter if O is odd. Returns the filters whose dbias it summed.
int direct_weight_grad_group(const ConvGeom& g, const float* dy, const float* y, const float* x,
                             const int* tap_at, int count, bool bias, float* lanes) {
  const int kk = g.k(), tb_end = kk / kTaps * kTaps;
  int o_begin = 0, biased = 0;
#if ORTHORL_CONV_DIRECT512
  o_begin = dw512_filters(g);
  const int t512_end = kk / kTaps512 * kTaps512;
  for (int o0 = 0; o0 < o_begin; o0 += 2 * kDwPairs) {
    if (rows3_fit(g)) {
      if (bias) direct_weight_grad3x3<true>(g, dy, y, x, count, o0, 0, lanes);
      for (int ch = bias ? 1 : 0; ch < g.c; ++ch)
        direct_weight_grad3x3<false>(g, dy, y, x, count, o0, ch, lanes);
      biased = bias ? o_begin : 0;
      continue;
    }
    for (int t0 = 0; t0 < t512_end; t0 += kTaps512)
      direct_weight_grad512(g, dy, y, x, tap_at, count, o0, t0, lanes);
    for (int t0 = t512_end; t0 < kk; ++t0)
      for (int f = o0; f < o0 + 2 * kDwPairs; f += kDwFb)
        direct_weight_grad<kDwFb, 1>(g, dy, y, x, tap_at, count, f, t0, lanes);
  }
#endif
  const int fb_end = o_begin + (g.o - o_begin) / kDwFb * kDwFb;
  for (int o0 = o_begin; o0 < fb_end; o0 += kDwFb) {
    for (int t0 = 0; t0 < tb_end; t0 += kTaps)
      direct_weight_grad<kDwFb, kTaps>(g, dy, y, x, tap_at, count, o0, t0, lanes);
    for (int t0 = tb_end; t0 < kk; ++t0)
      direct_weight_grad<kDwFb, 1>(g, dy, y, x, tap_at, count, o0, t0, lanes);
  }
  for (int o0 = fb_end; o0 < g.o; ++o0)
    for (int t0 = 0; t0 < kk; ++t0)
      direct_weight_grad<1, 1>(g, dy, y, x, tap_at, count, o0, t0, lanes);
  return biased;
}

// The sum of a vector's 8 lanes, in lane order.
float lane_sum(const float* l) {
  float s = 0;
  for (int i = 0; i < kLanes; ++i) s += l[i];
  return s;
}

// dW and dbias of the direct path: per chunk, 8 lanes per (filter, tap) and per filter, summed
// over the chunk's samples and rows; then the lanes in order, and the chunks in order.
void direct_backward(Tape<float>& t, Node<float>& n) {
  const Tensor& v = t.value({n.in[0]});
  const Tensor& k = t.value({n.in[1]});
  const ConvGeom g{v.dim(0), v.dim(1), v.dim(2), v.dim(3), k.dim(0), n.i[0],
                   n.i[1],   n.i[2],   n.i[3],   n.i[4],   n.i[5]};
  const bool dw_wanted = t.requires_grad({n.in[1]}), db_wanted = t.requires_grad({n.in[2]});
  const int64_t ok = int64_t(g.o) * g.k(), per_chunk = (ok + g.o) * kLanes;
  const int chw = g.c * g.h * g.w, op = g.o * g.p();
  n.scratch.resize(Shape{int(g.chunks() * per_chunk)});
  n.scratch.zero();
  const int* tap_at = n.index.data();
  const float* y = n.i[6] ? n.value.data() : nullptr;  // relu: dy masks by y
  for_each_chunk(g, [&](int s0, int s1) {
    float* lanes = n.scratch.data() + (s0 / g.chunk_samples()) * per_chunk;
    int biased = 0;  // the filters whose dbias came with dW
    for (int s = s0; dw_wanted && s < s1; s += kGroup)
      biased = direct_weight_grad_group(g, n.grad.data() + int64_t(s) * op,
                                        y ? y + int64_t(s) * op : y, v.data() + int64_t(s) * chw,
                                        tap_at, std::min(kGroup, s1 - s), db_wanted, lanes);
    for (int s = s0; s < s1; ++s) {
      for (int f = biased; db_wanted && f < g.o; ++f) {
        __m256 acc = _mm256_loadu_ps(lanes + (ok + f) * kLanes);
        for (int oy = 0; oy < g.oh; ++oy)
          acc = _mm256_add_ps(
              acc, load_dy(n.grad.data(), y, int64_t(s) * op + (f * g.oh + oy) * kLanes));
        _mm256_storeu_ps(lanes + (ok + f) * kLanes, acc);
      }
    }
  });
  float* dw = dw_wanted ? t.grad({n.in[1]}).data() : nullptr;
  float* db = db_wanted ? t.grad({n.in[2]}).data() : nullptr;
  for (int c = 0; c < g.chunks(); ++c) {
    const float* lanes = n.scratch.data() + c * per_chunk;
    for (int64_t e = 0; dw && e < ok; ++e) dw[e] += lane_sum(lanes + e * kLanes);
    for (int f = 0; db && f < g.o; ++f) db[f] += lane_sum(lanes + (ok + f) * kLanes);
  }
}

#endif  // ORTHORL_CONV_DIRECT

}  // namespace

// yt = patches W^T + bias (one product over all R rows), y_n = yt_n^T;  dyt_n = dy_n^T,
// dW += sum over chunks of dyt_c^T patches_c,  dbias += column sums of dyt,
// dpatches = dyt W, scattered back onto dx (col2im).
template <typename T>
Var conv2d(Tape<T>& t, Var x, Var w, Var bias, int stride, int padding, bool relu) {
  const TensorT<T>& v = t.value(x);
  const TensorT<T>& k = t.value(w);
  ORTHORL_CHECK(v.rank() == 4 && k.rank() == 4 && v.dim(1) == k.dim(1),
                "conv2d: x " + v.shape().str() + " with w " + k.shape().str() +
                    "; accepted: x (N,C,H,W) and w (O,C,KH,KW) with equal C");
  ORTHORL_CHECK(stride >= 1 && padding >= 0, "conv2d: stride " + std::to_string(stride) +
                                                 ", padding " + std::to_string(padding) +
                                                 "; accepted: stride >= 1, padding >= 0");
  ConvGeom g{v.dim(0), v.dim(1), v.dim(2), v.dim(3), k.dim(0), k.dim(2),
             k.dim(3), stride,   padding,  0,        0};
  g.oh = (g.h + 2 * padding - g.kh) / stride + 1;
  g.ow = (g.w + 2 * padding - g.kw) / stride + 1;
  ORTHORL_CHECK(g.oh >= 1 && g.ow >= 1,
                "conv2d: kernel " + k.shape().str() + " does not fit input " + v.shape().str());
  ORTHORL_CHECK(t.value(bias).numel() == g.o, "conv2d: bias " + t.value(bias).shape().str() +
                                                  "; accepted: " + std::to_string(g.o) +
                                                  " elements");
  Node<T>& n = t.push(relu ? "conv2d_relu" : "conv2d", {x, w, bias});
  n.i = {g.kh, g.kw, stride, padding, g.oh, g.ow, relu};
  n.value.resize(Shape{g.n, g.o, g.oh, g.ow});
#if ORTHORL_CONV_DIRECT
  if constexpr (std::is_same_v<T, float>) {
    if (direct_fits(g) && !t.requires_grad(x)) {
      // The offset of every tap into a sample's x, (channel, ky, kx) order; y straight from x.
      n.index.resize(size_t(g.k()));
      for (int ch = 0, e = 0; ch < g.c; ++ch)
        for (int ky = 0; ky < g.kh; ++ky)
          for (int kx = 0; kx < g.kw; ++kx) n.index[size_t(e++)] = (ch * g.h + ky) * g.w + kx;
      n.aux.resize(Shape{int(packed_floats(g))});
      pack_filters(g, k.data(), n.aux.data());
      const int chw = g.c * g.h * g.w, op = g.o * g.p();
      for_each_chunk(g, [&](int s0, int s1) {
        for (int s = s0; s < s1; ++s)
          direct_forward_sample(g, v.data() + int64_t(s) * chw, n.aux.data(), t.value(bias).data(),
                                n.index.data(), relu, n.value.data() + int64_t(s) * op);
      });
      n.backward = direct_backward;
      return Var{t.size() - 1};
    }
  }
#endif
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
          n.scratch.mat(), false, GemmEpilogue<T>{t.value(bias).data(), relu});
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
      // dyt_s (P, O) = dy_s^T (with relu, 0 where y is); this chunk's dW (O, K) = dyt^T patches
      // and dbias = sums of dyt.
      for (int s = s0; s < s1; ++s) {
        Eigen::Map<MatrixRM<T>> dyt_s(dyt + int64_t(s) * op, g.p(), g.o);
        const auto dy_s = cmap(n.grad.data() + int64_t(s) * op, g.o, g.p());
        if (n.i[6])
          dyt_s = (cmap(n.value.data() + int64_t(s) * op, g.o, g.p()).array() > T(0))
                      .select(dy_s.array(), T(0))
                      .matrix()
                      .transpose();
        else
          dyt_s = dy_s.transpose();
      }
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

template Var conv2d<float>(Tape<float>&, Var, Var, Var, int, int, bool);
template Var conv2d<double>(Tape<double>&, Var, Var, Var, int, int, bool);

}  // namespace orthorl::autograd
