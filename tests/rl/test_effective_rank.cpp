#include <doctest/doctest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "rl/core/effective_rank.hpp"
#include "tensor/linalg.hpp"
#include "tensor/rng.hpp"

using namespace orthorl;
using namespace orthorl::rl;

namespace {
// N = batch rows, d = feature width, r = the rank built into a matrix.
using Mat = MatrixRM<double>;

// One tolerance for the normalised ranks, which are ratios of small integers.
constexpr double kTol = 1e-15;
bool near(double a, double b) { return std::abs(a - b) <= kTol; }

Mat gaussian(int rows, int cols, Rng& rng) {
  Mat m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = rng.normal();
  return m;
}

// A random d x d rotation: the Q of a Gaussian's QR.
Mat rotation(int d, Rng& rng) { return linalg::thin_qr_q<double>(gaussian(d, d, rng)); }
}  // namespace

TEST_CASE("k_eff counts the singular values that hold 99% of the mass") {
  // Mass 0.5, 0.3, 0.195, 0.005: the first three hold 99.5%.
  CHECK(effective_rank_of_singular_values(std::vector<double>{50, 30, 19.5, 0.5}) == 3);
  // Mass 0.5, 0.3, 0.18, 0.02: all four are needed.
  CHECK(effective_rank_of_singular_values(std::vector<double>{50, 30, 18, 2}) == 4);
  // A larger delta keeps fewer.
  CHECK(effective_rank_of_singular_values(std::vector<double>{50, 30, 18, 2}, 0.25) == 2);
  CHECK(effective_rank_of_singular_values(std::vector<double>{1}) == 1);
}

TEST_CASE("features spread evenly over d directions have full effective rank") {
  // [I; -I] (2d, d): mean zero, every singular value sqrt(2).
  constexpr int kD = 8;
  Mat x(2 * kD, kD);
  x << Mat::Identity(kD, kD), -Mat::Identity(kD, kD);
  const EffectiveRank r = effective_rank<double>(x, kD);
  CHECK(r.k_eff == kD);
  CHECK(r.k == kD);
  CHECK(near(r.normalized, 1.0));
}

TEST_CASE("centring removes a direction: the identity has effective rank d - 1") {
  constexpr int kD = 8;
  CHECK(effective_rank<double>(Mat::Identity(kD, kD), kD).k_eff == kD - 1);
}

TEST_CASE("isotropic features of width 128 reach at most 127 with delta = 0.01") {
  // [I; -I] again: 128 equal singular values, and 127 / 128 is the first mass >= 0.99.
  constexpr int kD = 128;
  Mat x(2 * kD, kD);
  x << Mat::Identity(kD, kD), -Mat::Identity(kD, kD);
  const EffectiveRank r = effective_rank<double>(x, kD);
  CHECK(r.k_eff == 127);
  CHECK(near(r.normalized, 127.0 / 128.0));
}

TEST_CASE("products of rank r have effective rank r, in float and double") {
  Rng rng(11, 0);
  for (int r : {1, 2, 4, 7}) {
    CAPTURE(r);
    // X = A C with A (200, r), C (r, 32): the centred matrix keeps rank r.
    const Mat x = gaussian(200, r, rng) * gaussian(r, 32, rng);
    CHECK(effective_rank<double>(x, 32).k_eff == r);
    const MatrixRM<float> xf = x.cast<float>();
    CHECK(effective_rank<float>(xf, 32).k_eff == r);
  }
}

TEST_CASE("a rotation of a rank-r matrix keeps its effective rank") {
  Rng rng(12, 0);
  const Mat x = gaussian(150, 3, rng) * gaussian(3, 16, rng);
  const Mat q = rotation(16, rng);
  REQUIRE(linalg::orthonormality_error<double>(q) < 1e-12);
  const Mat rotated = x * q;
  CHECK(effective_rank<double>(x, 16).k_eff == 3);
  CHECK(effective_rank<double>(rotated, 16).k_eff == 3);
}

TEST_CASE("features without variance have effective rank 0") {
  // The zero matrix, identical non-zero rows, and a single row.
  CHECK(effective_rank<double>(Mat::Zero(10, 4), 4).k_eff == 0);
  CHECK(near(effective_rank<double>(Mat::Zero(10, 4), 4).normalized, 0.0));
  Mat same(5, 3);
  same.rowwise() = Eigen::RowVector3d(0.1, -2.7, 1e6);
  CHECK(effective_rank<double>(same, 3).k_eff == 0);
  CHECK(effective_rank<double>(Mat::Ones(1, 6), 6).k_eff == 0);
}

TEST_CASE("the normalised rank divides by the k passed in") {
  Rng rng(13, 0);
  const Mat x = gaussian(100, 2, rng) * gaussian(2, 4, rng);
  // A width-4 bottleneck using 2 directions, and the same features read as part of 8.
  CHECK(near(effective_rank<double>(x, 4).normalized, 0.5));
  CHECK(near(effective_rank<double>(x, 8).normalized, 0.25));
  // The tensor overload gives the same.
  const Tensor t = Tensor::from_matrix(x.cast<float>());
  CHECK(effective_rank(t, 4).k_eff == 2);
}

TEST_CASE("bad effective-rank input is refused with the bad value named") {
  CHECK_THROWS_WITH_AS(effective_rank<double>(Mat::Ones(4, 4), 3),
                       "effective_rank: k = 3 for features (4,4); expected k >= d (the "
                       "bottleneck dimension or the layer width)",
                       std::invalid_argument);
  Mat bad = Mat::Ones(3, 2);
  bad(1, 1) = std::nan("");
  CHECK_THROWS_AS(effective_rank<double>(bad, 2), std::invalid_argument);
  CHECK_THROWS_AS(effective_rank<double>(Mat(0, 2), 2), std::invalid_argument);
  CHECK_THROWS_AS(effective_rank<double>(Mat::Identity(3, 3), 3, 0.0), std::invalid_argument);
  CHECK_THROWS_AS(effective_rank(Tensor({2, 2, 2}), 2), std::invalid_argument);
}
