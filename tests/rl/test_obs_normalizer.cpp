#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include "rl/agents/obs_normalizer.hpp"
#include "tensor/error.hpp"
#include "tensor/rng.hpp"

using namespace orthorl;
using namespace orthorl::rl;

TEST_CASE("the running observation statistics equal a two-pass mean and variance of every row") {
  // 3 batches of 4 rows of 2 columns, merged one by one, against the mean and population variance
  // of all 12 rows with the initial (mean 0, var 1, count 1e-4) as a 13th row of that weight.
  Rng rng(3);
  ObsNormalizer norm(2, 10);
  std::vector<float> all;
  for (int b = 0; b < 3; ++b) {
    std::vector<float> batch(8);
    for (float& x : batch) x = float(rng.uniform(-3, 5));
    norm.update(batch);
    all.insert(all.end(), batch.begin(), batch.end());
  }
  const double c0 = ObsNormalizer::kInitialCount, n = c0 + 12;
  CHECK(norm.count() == doctest::Approx(n));
  for (int j = 0; j < 2; ++j) {
    double mean = 0, m2 = 0;
    for (int r = 0; r < 12; ++r) mean += all[size_t(r) * 2 + j];
    mean /= n;  // the initial row contributes c0 x 0
    for (int r = 0; r < 12; ++r) m2 += std::pow(all[size_t(r) * 2 + j] - mean, 2);
    m2 += c0 * (1 + mean * mean);  // the initial row: variance 1 around 0
    CHECK(norm.mean()[size_t(j)] == doctest::Approx(mean).epsilon(1e-12));
    CHECK(norm.var()[size_t(j)] == doctest::Approx(m2 / n).epsilon(1e-12));
  }
}

TEST_CASE("normalised observations are centred, scaled and clipped") {
  ObsNormalizer norm(1, 2);
  const std::vector<float> batch = {1, 3};  // mean ~2, variance ~1
  norm.update(batch);
  const std::vector<float> in = {2, 3, 100, -100};
  std::vector<float> out(4);
  norm.normalize(in, out);
  const double sd = std::sqrt(norm.var()[0] + ObsNormalizer::kEpsilon);
  CHECK(out[0] == doctest::Approx((2 - norm.mean()[0]) / sd));
  CHECK(out[1] == doctest::Approx((3 - norm.mean()[0]) / sd));
  CHECK(out[2] == 2);
  CHECK(out[3] == -2);
  CHECK_THROWS_AS(norm.normalize(in, std::span<float>(out).first(3)), std::invalid_argument);
  CHECK_THROWS_AS(norm.update(std::vector<float>{}), std::invalid_argument);
}

TEST_CASE("the observation statistics round-trip through a checkpoint and refuse another size") {
  ObsNormalizer a(3, 10);
  a.update(std::vector<float>{1, 2, 3, 4, 5, 7});
  Archive w = Archive::writer();
  w("norm", a);
  ObsNormalizer b(3, 10);
  Archive r = Archive::reader(w.bytes(), "test");
  r("norm", b);
  CHECK(b.count() == a.count());
  for (int j = 0; j < 3; ++j) {
    CHECK(b.mean()[size_t(j)] == a.mean()[size_t(j)]);
    CHECK(b.var()[size_t(j)] == a.var()[size_t(j)]);
  }
  ObsNormalizer other(4, 10);
  Archive again = Archive::reader(w.bytes(), "test");
  CHECK_THROWS_WITH_AS(again("norm", other), doctest::Contains("holds size 3"), RunError);
}
