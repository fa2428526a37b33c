// General matrix product on row-major storage: C = op(A) op(B), or C += op(A) op(B).
//
//   M = rows of C, N = columns of C, K = the inner dimension.
//   op(A) (M, K) is A (M, K) or, transposed, the transpose of A (K, M); op(B) (K, N) likewise.
//
// float32 products run on orthorl's own AVX-512 kernels when the build targets AVX-512 (and
// the CMake option ORTHORL_GEMM_KERNEL, default ON, is kept):
//   tiles: a register tile of 8 rows x 32 columns (x 16 for the last, narrow panel), op(B)
//          packed into 32-column panels of at most 256 rows so that a panel stays in L1, op(A)
//          read in place, and an optional epilogue (bias, relu) applied before C is stored;
//   dots:  for narrow products (2 <= N < 16, K >= 64, A as stored): vectors along K, 4 x 4 dot
//          products at a time (an OrthoProjection H = Z B, a Q head over a wide input).
// At the shapes of orthorl's networks the tiles reach about 90% of this CPU's single-core peak,
// against about 60% for Eigen's GEMM (bench/bench_matmul). float64, and the small narrow
// products that remain, go through Eigen.
//
// Determinism: each element of C is summed over k in a fixed order that depends only on K,
// so the bits depend on the shapes and the inputs, never on threads or alignment.
//
// Threads: a product of at least kGemmSplitMacs multiply-adds is cut into row blocks of C whose
// count and bounds depend on (M, N, K) alone (gemm_row_blocks), and each block is one product of
// its own, on the kernel or on Eigen. The blocks run on up to gemm_threads() threads of an
// OpenMP team; whether one thread runs them all or several share them, each block computes the
// same bits, so the result does not depend on the thread count. Smaller products (every DQN
// product at the presets' shapes) run as one product, exactly as without threads.
#pragma once

#include <algorithm>

#include "tensor/tensor.hpp"

namespace orthorl {

// Which code computes a float32 product of op(A) (M, K) and op(B) (K, N).
enum class GemmPath { kTiles, kDots, kEigen };
inline constexpr int kGemmNarrow = 16;  // fewer columns than this, A as stored: dots or Eigen
inline constexpr int kGemmDotMinK = 64;  // dots need a long inner dimension to amortise reductions
GemmPath gemm_path(int m, int n, int k, bool trans_a);
// "orthorl AVX-512 kernels" or "Eigen": what this build runs float32 products on.
const char* gemm_backend();

// The threads the calling thread's large products (and for_each_block) may use; 1 by default
// and in every OpenMP worker, so a block never forks again; 0 sets omp_get_max_threads().
void set_gemm_threads(int threads);
int gemm_threads();
// Sets gemm_threads() for a scope, then restores the previous value.
class GemmThreadsScope {
 public:
  explicit GemmThreadsScope(int threads) : previous_(gemm_threads()) { set_gemm_threads(threads); }
  ~GemmThreadsScope() { set_gemm_threads(previous_); }
  GemmThreadsScope(const GemmThreadsScope&) = delete;
  GemmThreadsScope& operator=(const GemmThreadsScope&) = delete;

 private:
  int previous_;
};

// Work of W multiply-adds is cut into gemm_blocks(W) blocks: 1 below kGemmSplitMacs (a fork and
// join would cost more than it saves), else one block per kGemmSplitMacs / 2, at most
// kGemmMaxBlocks. A product's row blocks (at least kGemmMinBlockRows rows each) follow from it.
inline constexpr int64_t kGemmSplitMacs = int64_t(1) << 24;
inline constexpr int kGemmMaxBlocks = 4;
inline constexpr int kGemmMinBlockRows = 8;
int gemm_blocks(int64_t macs);
int gemm_row_blocks(int m, int n, int k);
// A pass over E elements with no product in it (a copy, an element-wise update) is cut into
// stream_blocks(E) blocks: 1 below kStreamSplitElements, else one per kStreamSplitElements / 2,
// at most kGemmMaxBlocks.
inline constexpr int64_t kStreamSplitElements = int64_t(1) << 17;
int stream_blocks(int64_t elements);

// Runs f(b) for b = 0 .. blocks - 1, on up to gemm_threads() threads. The blocks must write
// disjoint memory; what each computes must not depend on which thread runs it.
template <typename F>
void for_each_block(int blocks, F&& f) {
  const int threads = std::min(gemm_threads(), blocks);
  if (threads <= 1) {
    for (int b = 0; b < blocks; ++b) f(b);
    return;
  }
#pragma omp parallel for num_threads(threads) schedule(static, 1)
  for (int b = 0; b < blocks; ++b) f(b);
}

// What a product does to C after the sum, while C is still in registers: add a bias row
// (N values, broadcast over the rows), then clamp at zero.
template <typename T>
struct GemmEpilogue {
  const T* bias = nullptr;  // (N), or none
  bool relu = false;
};

// A (rows, cols) row-major view of contiguous storage, as gemm takes its operands.
template <typename T>
Eigen::Map<const MatrixRM<T>> cmap(const T* data, int64_t rows, int64_t cols) {
  return Eigen::Map<const MatrixRM<T>>(data, rows, cols);
}

// C (M, N) = f(op(A) op(B)), or C = f(C + op(A) op(B)) when accumulate, f the epilogue.
// The maps must not overlap C.
template <typename T>
void gemm(const Eigen::Map<const MatrixRM<T>>& a, bool trans_a,
          const Eigen::Map<const MatrixRM<T>>& b, bool trans_b, Eigen::Map<MatrixRM<T>> c,
          bool accumulate, GemmEpilogue<T> epilogue = {});

}  // namespace orthorl
