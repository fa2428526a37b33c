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
#pragma once

#include "tensor/tensor.hpp"

namespace orthorl {

// Which code computes a float32 product of op(A) (M, K) and op(B) (K, N).
enum class GemmPath { kTiles, kDots, kEigen };
inline constexpr int kGemmNarrow = 16;  // fewer columns than this, A as stored: dots or Eigen
inline constexpr int kGemmDotMinK = 64;  // dots need a long inner dimension to amortise reductions
GemmPath gemm_path(int m, int n, int k, bool trans_a);
// "orthorl AVX-512 kernels" or "Eigen": what this build runs float32 products on.
const char* gemm_backend();

// What a product does to C after the sum, while C is still in registers: add a bias row
// (N values, broadcast over the rows), then clamp at zero.
template <typename T>
struct GemmEpilogue {
  const T* bias = nullptr;  // (N), or none
  bool relu = false;
};

// C (M, N) = f(op(A) op(B)), or C = f(C + op(A) op(B)) when accumulate, f the epilogue.
// The maps must not overlap C.
template <typename T>
void gemm(const Eigen::Map<const MatrixRM<T>>& a, bool trans_a,
          const Eigen::Map<const MatrixRM<T>>& b, bool trans_b, Eigen::Map<MatrixRM<T>> c,
          bool accumulate, GemmEpilogue<T> epilogue = {});

}  // namespace orthorl
