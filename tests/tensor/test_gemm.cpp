// gemm: every transpose case, overwrite and accumulate, against a float64 reference, on shapes
// that hit the kernel's full tiles, its row and column edges, several K panels, and Eigen's path.
// M = rows of C, N = columns of C, K = inner dimension.
#include <doctest/doctest.h>

#include <string>
#include <vector>

#include "tensor/gemm.hpp"
#include "tensor/rng.hpp"

using namespace orthorl;

namespace {

using MapF = Eigen::Map<const MatrixRM<float>>;

MatrixRM<float> uniform(int rows, int cols, Rng& rng) {
  MatrixRM<float> x(rows, cols);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) x(i, j) = float(rng.uniform(-1, 1));
  return x;
}

// Max |C - reference| / (|op(A)| |op(B)| summed over K), the float32 rounding scale.
double gemm_error(int m, int n, int k, bool ta, bool tb, bool accumulate, uint64_t seed) {
  Rng rng(seed);
  const MatrixRM<float> a = ta ? uniform(k, m, rng) : uniform(m, k, rng);
  const MatrixRM<float> b = tb ? uniform(n, k, rng) : uniform(k, n, rng);
  MatrixRM<float> c = uniform(m, n, rng);
  const MatrixRM<double> c0 = c.cast<double>();
  gemm<float>(MapF(a.data(), a.rows(), a.cols()), ta, MapF(b.data(), b.rows(), b.cols()), tb,
              Eigen::Map<MatrixRM<float>>(c.data(), m, n), accumulate);
  MatrixRM<double> oa = a.cast<double>(), ob = b.cast<double>();
  if (ta) oa.transposeInPlace();
  if (tb) ob.transposeInPlace();
  MatrixRM<double> ref = oa * ob;
  if (accumulate) ref += c0;
  const MatrixRM<double> scale = oa.cwiseAbs() * ob.cwiseAbs();
  return ((c.cast<double>() - ref).cwiseAbs().array() / (scale.array() + 1.0)).maxCoeff();
}

}  // namespace

TEST_CASE("gemm matches a float64 product for every transpose, edge and K panel") {
  struct Case {
    int m, n, k;
  };
  // Full tiles; row edges (M % 8); column edges (N % 32, N % 16); K % 16 != 0 for the transposed
  // packing; K above one 256-row panel; tiny K and M; narrow N (the 16-column tile, the dots
  // with row, column and K edges, and Eigen).
  const std::vector<Case> cases{{128, 128, 128}, {8, 32, 8},    {13, 40, 17}, {100, 47, 300},
                                {9, 16, 600},    {64, 8, 31},   {3, 128, 128}, {128, 2, 128},
                                {128, 128, 4},   {33, 65, 257}, {1, 1, 1},    {1, 40, 1},
                                {4, 128, 128},   {128, 4, 128}, {30, 15, 9},  {128, 2, 64},
                                {7, 3, 77},      {130, 15, 200}};
  int seed = 0;
  for (const Case& s : cases)
    for (int t = 0; t < 4; ++t)
      for (bool acc : {false, true}) {
        CAPTURE(s.m);
        CAPTURE(s.n);
        CAPTURE(s.k);
        CAPTURE(t);
        CAPTURE(acc);
        CHECK(gemm_error(s.m, s.n, s.k, t & 1, t & 2, acc, ++seed) < 1e-6);
      }
}

TEST_CASE("gemm's bits do not depend on where the operands sit in memory") {
  // The kernel reads unaligned as fast as aligned and never peels by alignment: the same values
  // at another offset give the same bits.
  const int m = 37, n = 70, k = 129;
  Rng rng(7);
  const MatrixRM<float> a = uniform(m, k, rng), b = uniform(n, k, rng);
  std::vector<float> shifted_a(a.size() + 1), shifted_b(b.size() + 3);
  std::copy(a.data(), a.data() + a.size(), shifted_a.begin() + 1);
  std::copy(b.data(), b.data() + b.size(), shifted_b.begin() + 3);
  MatrixRM<float> c1(m, n), c2(m, n);
  gemm<float>(MapF(a.data(), m, k), false, MapF(b.data(), n, k), true,
              Eigen::Map<MatrixRM<float>>(c1.data(), m, n), false);
  gemm<float>(MapF(shifted_a.data() + 1, m, k), false, MapF(shifted_b.data() + 3, n, k), true,
              Eigen::Map<MatrixRM<float>>(c2.data(), m, n), false);
  CHECK(std::equal(c1.data(), c1.data() + c1.size(), c2.data()));
}

TEST_CASE("gemm rejects operands whose shapes do not chain") {
  MatrixRM<float> a(4, 5), b(6, 3), c(4, 3);
  CHECK_THROWS_WITH_AS(gemm<float>(MapF(a.data(), 4, 5), false, MapF(b.data(), 6, 3), false,
                                   Eigen::Map<MatrixRM<float>>(c.data(), 4, 3), false),
                       doctest::Contains("op(A) (4,5) x op(B) (6,3)"), std::invalid_argument);
}

TEST_CASE("gemm says which code computes a product") {
  if (std::string(gemm_backend()) == "Eigen") {
    CHECK(gemm_path(128, 128, 128, false) == GemmPath::kEigen);
    return;
  }
  CHECK(std::string(gemm_backend()) == "orthorl AVX-512 kernels");
  CHECK(gemm_path(128, 128, 128, false) == GemmPath::kTiles);
  CHECK(gemm_path(4, 128, 4, false) == GemmPath::kTiles);
  CHECK(gemm_path(128, 2, 128, true) == GemmPath::kTiles);
  CHECK(gemm_path(128, 4, 128, false) == GemmPath::kDots);
  CHECK(gemm_path(128, 2, 4, false) == GemmPath::kEigen);
  CHECK(gemm_path(128, 1, 128, false) == GemmPath::kEigen);
}

TEST_CASE("gemm's epilogue adds the bias row and clamps, on the kernel's path and Eigen's") {
  // 70 columns: the tiles with a column edge, over two K panels (the epilogue must run once,
  // after the last); 5: the dots; 2 columns over K = 4: Eigen.
  for (auto [n, k] : {std::pair{70, 300}, std::pair{5, 300}, std::pair{2, 4}}) {
    CAPTURE(n);
    const int m = 19;
    Rng rng(11);
    const MatrixRM<float> a = uniform(m, k, rng), b = uniform(k, n, rng), bias = uniform(1, n, rng);
    MatrixRM<float> plain(m, n), fused(m, n);
    gemm<float>(MapF(a.data(), m, k), false, MapF(b.data(), k, n), false,
                Eigen::Map<MatrixRM<float>>(plain.data(), m, n), false);
    gemm<float>(MapF(a.data(), m, k), false, MapF(b.data(), k, n), false,
                Eigen::Map<MatrixRM<float>>(fused.data(), m, n), false,
                GemmEpilogue<float>{bias.data(), true});
    int clamped = 0;
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < n; ++j) {
        const float expected = std::max(plain(i, j) + bias(0, j), 0.0f);
        clamped += expected == 0.0f;
        CHECK(fused(i, j) == expected);
      }
    CHECK(clamped > 0);
    CHECK(clamped < m * n);
  }
}

TEST_CASE("gemm cuts only products of 2^24 multiply-adds or more into row blocks, by shape") {
  // The DQN presets' products (batch 128, widths 128 and 4) stay whole.
  CHECK(gemm_row_blocks(128, 128, 128) == 1);
  CHECK(gemm_row_blocks(128, 2, 128) == 1);
  CHECK(gemm_row_blocks(2048, 128, 4) == 1);
  // The PPO update's dense layer and its 64-row rollout forward; the conv's patches product.
  CHECK(gemm_row_blocks(1024, 256, 1024) == kGemmMaxBlocks);
  CHECK(gemm_row_blocks(64, 256, 1024) == 2);
  CHECK(gemm_row_blocks(65536, 16, 36) == kGemmMaxBlocks);
  // Never blocks of fewer than kGemmMinBlockRows rows.
  CHECK(gemm_row_blocks(12, 4096, 4096) == 1);
  CHECK(gemm_row_blocks(16, 4096, 4096) == 2);
  CHECK(gemm_blocks(kGemmSplitMacs - 1) == 1);
  CHECK(gemm_blocks(kGemmSplitMacs) == 2);
}

TEST_CASE("a product cut into row blocks matches a float64 product for every transpose case") {
  // 1001 x 257 x 130: three blocks of 334, 334 and 333 rows.
  REQUIRE(gemm_row_blocks(1001, 257, 130) == 3);
  int seed = 100;
  for (int threads : {1, 2})
    for (int t = 0; t < 4; ++t)
      for (bool acc : {false, true}) {
        CAPTURE(threads);
        CAPTURE(t);
        CAPTURE(acc);
        const GemmThreadsScope scope(threads);
        CHECK(gemm_error(1001, 257, 130, t & 1, t & 2, acc, ++seed) < 1e-6);
      }
}

TEST_CASE("a product cut into row blocks gives the same bits at 1, 2 and 3 threads") {
  const int m = 1001, n = 257, k = 130;
  Rng rng(13);
  const MatrixRM<float> a = uniform(k, m, rng), b = uniform(n, k, rng), bias = uniform(1, n, rng);
  const MatrixRM<float> c0 = uniform(m, n, rng);
  std::vector<MatrixRM<float>> out;
  for (int threads : {1, 2, 3}) {
    const GemmThreadsScope scope(threads);
    CHECK(gemm_threads() == threads);
    MatrixRM<float> c = c0, d(m, n);
    gemm<float>(MapF(a.data(), k, m), true, MapF(b.data(), n, k), true,
                Eigen::Map<MatrixRM<float>>(c.data(), m, n), true);
    gemm<float>(MapF(a.data(), k, m), true, MapF(b.data(), n, k), true,
                Eigen::Map<MatrixRM<float>>(d.data(), m, n), false,
                GemmEpilogue<float>{bias.data(), true});
    out.push_back(c);
    out.push_back(d);
  }
  CHECK(gemm_threads() == 1);
  for (size_t i = 2; i < out.size(); ++i) {
    CAPTURE(i);
    CHECK(std::equal(out[i].data(), out[i].data() + out[i].size(), out[i % 2].data()));
  }
}
