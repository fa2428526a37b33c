#include <doctest/doctest.h>

#include "tensor/linalg.hpp"
#include "tensor/rng.hpp"
#include "tensor/tensor.hpp"

using namespace orthorl;

TEST_CASE("tensor is row-major and its matrix view folds leading extents") {
  Tensor t(Shape{2, 3, 4});
  for (int i = 0; i < 24; ++i) t[i] = float(i);
  CHECK(t.rows() == 6);
  CHECK(t.cols() == 4);
  CHECK(t.mat()(1, 2) == 6.0f);
  t.reshape(Shape{4, 6});
  CHECK(t.mat()(1, 0) == 6.0f);
  CHECK_THROWS_AS(t.reshape(Shape{5, 5}), std::invalid_argument);
}

TEST_CASE("resize keeps capacity so that a reused buffer stops allocating") {
  Tensor t(Shape{100});
  const float* p = t.data();
  t.resize(Shape{10});
  t.resize(Shape{50, 2});
  CHECK(t.data() == p);
}

TEST_CASE("shape rejects rank above 4 and negative extents") {
  CHECK_THROWS_AS(Shape({1, 2, 3, 4, 5}), std::invalid_argument);
  CHECK_THROWS_AS(Shape({2, -1}), std::invalid_argument);
  CHECK(Shape({2, 3}).str() == "(2,3)");
}

TEST_CASE("identical compares bits and shapes") {
  Tensor a = Tensor::from_values(Shape{2}, {1.0f, 2.0f});
  Tensor b = a;
  CHECK(a.identical(b));
  b[1] = 2.0000002f;
  CHECK(!a.identical(b));
  b = a;
  b.reshape(Shape{1, 2});
  CHECK(!a.identical(b));
}

namespace {
linalg::Mat<double> gaussian(int m, int n, uint64_t seed) {
  Rng r(seed);
  linalg::Mat<double> a(m, n);
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < n; ++j) a(i, j) = r.normal();
  return a;
}
}  // namespace

TEST_CASE("thin QR gives orthonormal columns with a non-negative R diagonal") {
  const auto a = gaussian(20, 5, 1);
  const auto q = linalg::thin_qr_q<double>(a);
  CHECK(q.rows() == 20);
  CHECK(q.cols() == 5);
  CHECK(linalg::orthonormality_error<double>(q) < 1e-13);
  // R = Q^T A is upper triangular with non-negative diagonal and Q R = A.
  const linalg::Mat<double> r = q.transpose() * a;
  for (int j = 0; j < 5; ++j) CHECK(r(j, j) > 0);
  CHECK((q * r - a).cwiseAbs().maxCoeff() < 1e-12);
  CHECK_THROWS_AS(linalg::thin_qr_q<double>(gaussian(3, 5, 2)), std::invalid_argument);
}

TEST_CASE("thin SVD reconstructs the matrix and orders singular values") {
  const auto a = gaussian(12, 7, 3);
  const auto svd = linalg::thin_svd<double>(a);
  const linalg::Mat<double> back = svd.u * svd.s.asDiagonal() * svd.v.transpose();
  CHECK((back - a).cwiseAbs().maxCoeff() < 1e-12);
  for (int i = 1; i < 7; ++i) CHECK(svd.s(i - 1) >= svd.s(i));
  CHECK((linalg::singular_values<double>(a) - svd.s).cwiseAbs().maxCoeff() < 1e-12);
}

TEST_CASE("symmetric eigendecomposition reconstructs the matrix") {
  const auto g = gaussian(6, 6, 4);
  const linalg::Mat<double> a = g + g.transpose();
  const auto e = linalg::sym_eig<double>(a);
  const linalg::Mat<double> back = e.v * e.w.asDiagonal() * e.v.transpose();
  CHECK((back - a).cwiseAbs().maxCoeff() < 1e-12);
  CHECK_THROWS_AS(linalg::sym_eig<double>(gaussian(2, 3, 5)), std::invalid_argument);
}
