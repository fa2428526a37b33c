#include "check_helpers.hpp"
#include "tensor/linalg.hpp"
#include "theory/initializers.hpp"

using namespace orthorl;
using namespace orthorl::theory;
using orthorl::testing::check_holds;
using orthorl::testing::check_reports_failure;

TEST_CASE("QR, SVD and polar inits give B^T B = I to 1e-12") { check_holds(init_orthonormal()); }

TEST_CASE("QR, SVD and polar inits draw columns uniform on the sphere") {
  check_holds(init_uniform());
}

TEST_CASE("the sphere coordinate law is Archimedes' uniform one in R^3 and symmetric") {
  for (double t : {-1.0, -0.3, 0.0, 0.6, 1.0})
    CHECK(sphere_coordinate_cdf(3, t) == doctest::Approx((t + 1) / 2));
  CHECK(sphere_coordinate_cdf(9, 0.0) == doctest::Approx(0.5));
  CHECK(sphere_coordinate_cdf(9, 0.3) + sphere_coordinate_cdf(9, -0.3) == doctest::Approx(1.0));
  CHECK_THROWS_WITH_AS(sphere_coordinate_cdf(8, 0.0), doctest::Contains("accepted: odd D >= 3"),
                       std::invalid_argument);
}

TEST_CASE("init_orthonormal reports not-ok for a basis of unnormalised Gaussian columns") {
  InitConfig cfg = init_defaults();
  cfg.sources = {{"gaussian", [](int d, int k, Rng& rng) {
                    Tensor64 b(Shape{d, k});
                    for (int64_t i = 0; i < b.numel(); ++i) b[i] = rng.normal();
                    return b;
                  }}};
  check_reports_failure(init_orthonormal(cfg));
}

TEST_CASE("init_uniform reports not-ok for an orthonormal basis that is not uniform") {
  // QR of a matrix with entries in [0, 1): its first column lies in the positive orthant.
  InitConfig cfg = init_defaults();
  cfg.samples = 600;
  cfg.sources = {{"qr_of_uniform", [](int d, int k, Rng& rng) {
                    linalg::Mat<double> g(d, k);
                    for (int i = 0; i < d; ++i)
                      for (int j = 0; j < k; ++j) g(i, j) = rng.uniform();
                    return Tensor64::from_matrix(linalg::thin_qr_q<double>(g));
                  }}};
  check_reports_failure(init_uniform(cfg));
}
