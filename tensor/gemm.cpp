// M = rows of C, N = columns of C, K = inner dimension; a tile is kMr rows x kNr columns of C,
// a panel is kNr columns of op(B) over at most kKc rows of K.
#include "tensor/gemm.hpp"

#include <omp.h>

#include <algorithm>
#include <vector>

#if defined(__AVX512F__) && ORTHORL_GEMM_KERNEL
#define ORTHORL_AVX512_GEMM 1
#include <immintrin.h>
#endif

namespace orthorl {

namespace {

// C = f(op(A) op(B)) or C = f(C + op(A) op(B)) on Eigen's product, f the epilogue; the
// operands are maps, or row blocks of them.
template <typename T, typename OpA, typename OpB, typename C>
void eigen_product(const OpA& a, const OpB& b, C&& c, bool accumulate,
                   const GemmEpilogue<T>& epilogue) {
  if (!accumulate) c.setZero();
  c.noalias() += a * b;
  if (epilogue.bias)
    c.rowwise() += Eigen::Map<const Eigen::Matrix<T, 1, Eigen::Dynamic>>(epilogue.bias, c.cols());
  if (epilogue.relu) c = c.cwiseMax(T(0));
}

// Calls f(op(A), op(B)) with each operand as stored or transposed.
template <typename T, typename F>
void with_ops(const Eigen::Map<const MatrixRM<T>>& a, bool ta,
              const Eigen::Map<const MatrixRM<T>>& b, bool tb, F&& f) {
  if (!ta && !tb) f(a, b);
  if (!ta && tb) f(a, b.transpose());
  if (ta && !tb) f(a.transpose(), b);
  if (ta && tb) f(a.transpose(), b.transpose());
}

#if ORTHORL_AVX512_GEMM

constexpr int kMr = 8;    // rows of a register tile: 8 x 2 (or 8 x 1) accumulators of 16 floats
constexpr int kNr = 32;   // columns of a register tile and of a packed panel
constexpr int kKc = 256;  // rows of K per panel: 256 x 32 floats = 32 KB, inside L1

// The packing buffer of this thread: it grows to the largest product seen, then is reused.
float* pack_buffer(size_t floats) {
  thread_local std::vector<float> buffer;
  if (buffer.size() < floats) buffer.resize(floats);
  return buffer.data();
}

// The first n of 16 lanes (none for n <= 0).
__mmask16 lane_mask(int n) {
  return n >= 16 ? __mmask16(0xFFFF) : n <= 0 ? __mmask16(0) : __mmask16((1u << n) - 1u);
}

// Packs rows [p0, p0 + kc) of op(B) = B (K, N) into panels of kNr columns, zero-padded:
// panel j holds element (p, j * kNr + c) at dst[(j * kc + p - p0) * kNr + c].
void pack_b(const float* b, int ldb, int p0, int kc, int n, float* dst) {
  for (int j0 = 0; j0 < n; j0 += kNr) {
    const __mmask16 m0 = lane_mask(n - j0), m1 = lane_mask(n - j0 - 16);
    for (int p = 0; p < kc; ++p, dst += kNr) {
      const float* src = b + int64_t(p0 + p) * ldb + j0;
      _mm512_storeu_ps(dst, _mm512_maskz_loadu_ps(m0, src));
      _mm512_storeu_ps(dst + 16, _mm512_maskz_loadu_ps(m1, src + 16));
    }
  }
}

// Lane indices of _mm512_permutex2var_ps(a, idx, b) (an index of 16 + j takes b[j]) for the
// stages of transpose16: stage s, with d = 1 << s, pairs row i (bit d clear) with row i + d.
struct TransposeIndex {
  alignas(64) int lo[4][16];  // new row i:     a[j] where bit d of j is clear, else b[j - d]
  alignas(64) int hi[4][16];  // new row i + d: a[j + d] where bit d of j is clear, else b[j]
};
constexpr TransposeIndex make_transpose_index() {
  TransposeIndex t{};
  for (int s = 0; s < 4; ++s)
    for (int j = 0, d = 1 << s; j < 16; ++j) {
      t.lo[s][j] = (j & d) ? 16 + j - d : j;
      t.hi[s][j] = (j & d) ? 16 + j : j + d;
    }
  return t;
}
constexpr TransposeIndex kTransposeIndex = make_transpose_index();

// One stage of transpose16: rows i (bit d of i clear) and i + d swap their d-blocks of lanes.
// Written with compile-time bounds so that the 16 rows stay in registers.
template <int kStage>
inline void transpose_stage(__m512 r[16]) {
  constexpr int d = 1 << kStage;
  const __m512i lo = _mm512_load_si512(kTransposeIndex.lo[kStage]);
  const __m512i hi = _mm512_load_si512(kTransposeIndex.hi[kStage]);
#pragma GCC unroll 16
  for (int i = 0; i < 16; ++i)
    if (!(i & d)) {
      const __m512 a = r[i], b = r[i + d];
      r[i] = _mm512_permutex2var_ps(a, lo, b);
      r[i + d] = _mm512_permutex2var_ps(a, hi, b);
    }
}

// Transposes 16 rows of 16 floats in registers: stage d swaps bit d of the row index with bit d
// of the column index, so after the four stages element (i, j) sits at (j, i).
inline void transpose16(__m512 r[16]) {
  transpose_stage<0>(r);
  transpose_stage<1>(r);
  transpose_stage<2>(r);
  transpose_stage<3>(r);
}

// Packs rows [p0, p0 + kc) of op(B) = the transpose of B (N, K), in the layout of pack_b:
// 16 x 16 blocks of B are loaded (zero beyond its edges), transposed and stored.
void pack_b_transposed(const float* b, int ldb, int p0, int kc, int n, float* dst) {
  __m512 r[16];
  for (int j0 = 0; j0 < n; j0 += kNr) {
    float* panel = dst + int64_t(j0 / kNr) * kc * kNr;
    for (int half = 0; half < kNr; half += 16) {
      const int jb = j0 + half;
      for (int q = 0; q < kc; q += 16) {
        const __mmask16 mk = lane_mask(kc - q);
        for (int i = 0; i < 16; ++i)
          r[i] = jb + i < n ? _mm512_maskz_loadu_ps(mk, b + int64_t(jb + i) * ldb + p0 + q)
                            : _mm512_setzero_ps();
        transpose16(r);
        for (int i = 0; i < 16 && q + i < kc; ++i)
          _mm512_storeu_ps(panel + int64_t(q + i) * kNr + half, r[i]);
      }
    }
  }
}

// One register tile: C[0:rows, 0:16 kCols] (=|+=) sum over p < kc of op(A)(r, p) * panel(p, :),
// kCols = 2 (32 columns) or 1 (16 columns, for products narrower than that).
// op(A)(r, p) is a[r * lda + p] (A as stored) or a[p * lda + r] (A transposed). Columns beyond
// the masks are neither read nor written; rows beyond `rows` are computed but not stored.
// The epilogue's bias, when given, points at the bias of this tile's first column.
template <bool kTransA, int kCols>
void tile(int kc, const float* a, int lda, const float* panel, float* c, int ldc, int rows,
          const __mmask16 mask[2], bool accumulate, const GemmEpilogue<float>& epilogue) {
  constexpr int kRows = kMr;
  __m512 acc[kRows][kCols];
  for (int r = 0; r < kRows; ++r)
    for (int q = 0; q < kCols; ++q) acc[r][q] = _mm512_setzero_ps();
  for (int p = 0; p < kc; ++p) {
    __m512 bp[kCols];
    for (int q = 0; q < kCols; ++q) bp[q] = _mm512_loadu_ps(panel + p * kNr + 16 * q);
    for (int r = 0; r < kRows; ++r) {
      const __m512 ar = _mm512_set1_ps(kTransA ? a[int64_t(p) * lda + r] : a[int64_t(r) * lda + p]);
      for (int q = 0; q < kCols; ++q) acc[r][q] = _mm512_fmadd_ps(ar, bp[q], acc[r][q]);
    }
  }
  for (int r = 0; r < rows; ++r)
    for (int q = 0; q < kCols; ++q) {
      float* cr = c + int64_t(r) * ldc + 16 * q;
      __m512 v = acc[r][q];
      if (accumulate) v = _mm512_add_ps(_mm512_maskz_loadu_ps(mask[q], cr), v);
      if (epilogue.bias) v = _mm512_add_ps(v, _mm512_maskz_loadu_ps(mask[q], epilogue.bias + 16 * q));
      if (epilogue.relu) v = _mm512_max_ps(v, _mm512_setzero_ps());
      _mm512_mask_storeu_ps(cr, mask[q], v);
    }
}

// The tiles of one panel: full tiles read op(A) in place, the last rows (when M is not a
// multiple of the tile's rows) a zero-padded copy of them (kc x rows, in `edge`).
template <int kCols>
void panel_tiles(int kc, const float* a, int lda, bool ta, const float* panel, float* c, int ldc,
                 int m, const __mmask16 mask[2], bool acc, const GemmEpilogue<float>& f) {
  constexpr int kRows = kMr;
  const int m_full = m - m % kRows;
  for (int i0 = 0; i0 < m_full; i0 += kRows) {
    float* ct = c + int64_t(i0) * ldc;
    if (ta) {
      tile<true, kCols>(kc, a + i0, lda, panel, ct, ldc, kRows, mask, acc, f);
    } else {
      tile<false, kCols>(kc, a + int64_t(i0) * lda, lda, panel, ct, ldc, kRows, mask, acc, f);
    }
  }
  if (m_full == m) return;
  float edge[kKc * kRows];
  std::fill(edge, edge + kc * kRows, 0.0f);
  for (int p = 0; p < kc; ++p)
    for (int r = 0; r < m - m_full; ++r)
      edge[p * kRows + r] = ta ? a[int64_t(p) * lda + m_full + r] : a[int64_t(m_full + r) * lda + p];
  tile<true, kCols>(kc, edge, kRows, panel, c + int64_t(m_full) * ldc, ldc, m - m_full, mask, acc,
                    f);
}

// One stage of reduce16: the first `count` vectors fold pairwise (i with i + count) into
// count / 2 (d = count / 2): the stage of transpose16 that adds the pair's two rows instead
// of keeping both, so lanes with bit d clear hold partial sums of the first vector, lanes with
// bit d set those of the second.
template <int kStage>
inline void reduce_stage(__m512 v[16]) {
  constexpr int d = 1 << kStage;
  const __m512i lo = _mm512_load_si512(kTransposeIndex.lo[kStage]);
  const __m512i hi = _mm512_load_si512(kTransposeIndex.hi[kStage]);
#pragma GCC unroll 8
  for (int i = 0; i < d; ++i)
    v[i] = _mm512_add_ps(_mm512_permutex2var_ps(v[i], lo, v[i + d]),
                         _mm512_permutex2var_ps(v[i], hi, v[i + d]));
}

// Sums each of 16 vectors in a fixed order: lane j of the result is the sum of v[j]'s lanes.
inline __m512 reduce16(__m512 v[16]) {
  reduce_stage<3>(v);
  reduce_stage<2>(v);
  reduce_stage<1>(v);
  reduce_stage<0>(v);
  return v[0];
}

// Narrow products with A as stored: C[i][j] (=|+=) sum_p A[i][p] B'[j][p], B' = op(B)^T (N, K)
// with rows contiguous in K. Vectors run along K, in tiles of 4 rows x 4 columns (16
// accumulators), each reduced to its sum at the end in a fixed order. Rows and columns beyond
// the edges read row 0 of their tile again and are not stored. Used for N < 16 and K >= 64:
// an OrthoProjection (N = k) or a Q head (N = actions) over a wide input.
void dot_gemm(const float* a, int lda, const float* bt, int ldbt, float* c, int ldc, int m, int n,
              int k, bool accumulate, const GemmEpilogue<float>& epilogue) {
  constexpr int kR = 4, kC = 4;
  for (int i0 = 0; i0 < m; i0 += kR) {
    const float* ar[kR];
    for (int r = 0; r < kR; ++r) ar[r] = a + int64_t(i0 + (i0 + r < m ? r : 0)) * lda;
    for (int j0 = 0; j0 < n; j0 += kC) {
      const float* br[kC];
      for (int q = 0; q < kC; ++q) br[q] = bt + int64_t(j0 + (j0 + q < n ? q : 0)) * ldbt;
      __m512 acc[kR][kC];
      for (int r = 0; r < kR; ++r)
        for (int q = 0; q < kC; ++q) acc[r][q] = _mm512_setzero_ps();
      for (int p = 0; p < k; p += 16) {
        const __mmask16 mk = lane_mask(k - p);
        __m512 av[kR], bv[kC];
        for (int r = 0; r < kR; ++r) av[r] = _mm512_maskz_loadu_ps(mk, ar[r] + p);
        for (int q = 0; q < kC; ++q) bv[q] = _mm512_maskz_loadu_ps(mk, br[q] + p);
        for (int r = 0; r < kR; ++r)
          for (int q = 0; q < kC; ++q) acc[r][q] = _mm512_fmadd_ps(av[r], bv[q], acc[r][q]);
      }
      alignas(64) float sums[kR * kC];  // sums[r kC + q] = the sum of acc[r][q]'s lanes
      _mm512_store_ps(sums, reduce16(acc[0]));
      for (int r = 0; r < kR && i0 + r < m; ++r)
        for (int q = 0; q < kC && j0 + q < n; ++q) {
          float& out = c[int64_t(i0 + r) * ldc + j0 + q];
          float v = sums[r * kC + q];
          if (accumulate) v = out + v;
          if (epilogue.bias) v += epilogue.bias[j0 + q];
          if (epilogue.relu) v = std::max(v, 0.0f);
          out = v;
        }
    }
  }
}

void kernel_gemm(const float* a, int lda, bool ta, const float* b, int ldb, bool tb, float* c,
                 int ldc, int m, int n, int k, bool accumulate,
                 const GemmEpilogue<float>& epilogue) {
  const int panels = (n + kNr - 1) / kNr;
  float* packed = pack_buffer(size_t(std::min(k, kKc)) * panels * kNr);
  for (int p0 = 0; p0 < k; p0 += kKc) {
    const int kc = std::min(kKc, k - p0);
    if (tb) {
      pack_b_transposed(b, ldb, p0, kc, n, packed);
    } else {
      pack_b(b, ldb, p0, kc, n, packed);
    }
    const bool acc = accumulate || p0 > 0;
    const bool last = p0 + kc == k;  // the epilogue runs once, after the last panel of K
    // op(A) from row 0 and column p0 of this K panel: A (M, K) as stored, or A (K, M).
    const float* a0 = ta ? a + int64_t(p0) * lda : a + p0;
    for (int jp = 0; jp < panels; ++jp) {
      const int j0 = jp * kNr;
      const __mmask16 mask[2] = {lane_mask(n - j0), lane_mask(n - j0 - 16)};
      const float* panel = packed + int64_t(jp) * kc * kNr;
      const GemmEpilogue<float> f{last && epilogue.bias ? epilogue.bias + j0 : nullptr,
                                  last && epilogue.relu};
      if (n - j0 > 16) {
        panel_tiles<2>(kc, a0, lda, ta, panel, c + j0, ldc, m, mask, acc, f);
      } else {
        panel_tiles<1>(kc, a0, lda, ta, panel, c + j0, ldc, m, mask, acc, f);
      }
    }
  }
}

#endif  // ORTHORL_AVX512_GEMM

}  // namespace

const char* gemm_backend() {
#if ORTHORL_AVX512_GEMM
  return "orthorl AVX-512 kernels";
#else
  return "Eigen";
#endif
}

GemmPath gemm_path(int m, int n, int k, bool trans_a) {
#if ORTHORL_AVX512_GEMM
  if (m < 1 || n < 1 || k < 1) return GemmPath::kEigen;
  if (trans_a || n >= kGemmNarrow) return GemmPath::kTiles;
  if (n >= 2 && k >= kGemmDotMinK) return GemmPath::kDots;
#else
  (void)m, (void)n, (void)k, (void)trans_a;
#endif
  return GemmPath::kEigen;
}

namespace {

// Rows [r0, r0 + rows) of C from the same rows of op(A), on the path of the whole product.
template <typename T>
void gemm_rows(const Eigen::Map<const MatrixRM<T>>& a, bool trans_a,
               const Eigen::Map<const MatrixRM<T>>& b, bool trans_b, Eigen::Map<MatrixRM<T>>& c,
               bool accumulate, const GemmEpilogue<T>& epilogue, int r0, int rows) {
  const int m = int(c.rows());
#if ORTHORL_AVX512_GEMM
  if constexpr (std::is_same_v<T, float>) {
    const int n = int(c.cols()), k = int(trans_a ? a.rows() : a.cols());
    const GemmPath path = gemm_path(m, n, k, trans_a);
    const float* a0 = a.data() + (trans_a ? int64_t(r0) : int64_t(r0) * a.cols());
    float* c0 = c.data() + int64_t(r0) * n;
    if (path == GemmPath::kTiles) {
      kernel_gemm(a0, int(a.cols()), trans_a, b.data(), int(b.cols()), trans_b, c0, n, rows, n, k,
                  accumulate, epilogue);
      return;
    }
    if (path == GemmPath::kDots) {
      // B' = op(B)^T (N, K): B itself when transposed, else a copy (N x K floats, N < 16).
      const float* bt = b.data();
      int ldbt = int(b.cols());
      if (!trans_b) {
        float* copy = pack_buffer(size_t(n) * k);
        for (int p = 0; p < k; ++p)
          for (int j = 0; j < n; ++j) copy[int64_t(j) * k + p] = b(p, j);
        bt = copy;
        ldbt = k;
      }
      dot_gemm(a0, int(a.cols()), bt, ldbt, c0, n, rows, n, k, accumulate, epilogue);
      return;
    }
  }
#endif
  with_ops(a, trans_a, b, trans_b, [&](const auto& oa, const auto& ob) {
    if (r0 == 0 && rows == m) {
      eigen_product(oa, ob, c, accumulate, epilogue);
    } else {
      eigen_product(oa.middleRows(r0, rows), ob, c.middleRows(r0, rows), accumulate, epilogue);
    }
  });
}

thread_local int t_gemm_threads = 1;

}  // namespace

void set_gemm_threads(int threads) {
  t_gemm_threads = threads > 0 ? threads : omp_get_max_threads();
}
int gemm_threads() { return t_gemm_threads; }

int gemm_blocks(int64_t macs) {
  if (macs < kGemmSplitMacs) return 1;
  return int(std::min<int64_t>(kGemmMaxBlocks, macs / (kGemmSplitMacs / 2)));
}

int stream_blocks(int64_t elements) {
  if (elements < kStreamSplitElements) return 1;
  return int(std::min<int64_t>(kGemmMaxBlocks, elements / (kStreamSplitElements / 2)));
}

int gemm_row_blocks(int m, int n, int k) {
  return std::max(1, std::min(gemm_blocks(int64_t(m) * n * k), m / kGemmMinBlockRows));
}

template <typename T>
void gemm(const Eigen::Map<const MatrixRM<T>>& a, bool trans_a,
          const Eigen::Map<const MatrixRM<T>>& b, bool trans_b, Eigen::Map<MatrixRM<T>> c,
          bool accumulate, GemmEpilogue<T> epilogue) {
  const int m = int(trans_a ? a.cols() : a.rows()), k = int(trans_a ? a.rows() : a.cols());
  const int kb = int(trans_b ? b.cols() : b.rows()), n = int(trans_b ? b.rows() : b.cols());
  ORTHORL_CHECK(k == kb && c.rows() == m && c.cols() == n,
                "gemm: op(A) (" + std::to_string(m) + "," + std::to_string(k) + ") x op(B) (" +
                    std::to_string(kb) + "," + std::to_string(n) + ") into C (" +
                    std::to_string(c.rows()) + "," + std::to_string(c.cols()) +
                    "): accepted are op(A) (M,K), op(B) (K,N), C (M,N)");
  // Row blocks of ceil(M / blocks) rows, the last one shorter; one block is the whole product.
  const int blocks = gemm_row_blocks(m, n, k), rows = (m + blocks - 1) / blocks;
  for_each_block(blocks, [&](int blk) {
    const int r0 = blk * rows;
    gemm_rows(a, trans_a, b, trans_b, c, accumulate, epilogue, r0, std::min(rows, m - r0));
  });
}

template void gemm<float>(const Eigen::Map<const MatrixRM<float>>&, bool,
                          const Eigen::Map<const MatrixRM<float>>&, bool,
                          Eigen::Map<MatrixRM<float>>, bool, GemmEpilogue<float>);
template void gemm<double>(const Eigen::Map<const MatrixRM<double>>&, bool,
                           const Eigen::Map<const MatrixRM<double>>&, bool,
                           Eigen::Map<MatrixRM<double>>, bool, GemmEpilogue<double>);

}  // namespace orthorl
