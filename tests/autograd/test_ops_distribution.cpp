#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

#include "autograd/ops.hpp"
#include "grad_helpers.hpp"

using namespace orthorl;
using namespace orthorl::autograd;
using orthorl::testing::check_gradient;
using orthorl::testing::random_tensor;
using V = std::vector<Var>;
using T64 = Tape<double>;

TEST_CASE("the Gaussian log-density and entropy equal their hand-computed values") {
  // One row, two elements: mean (0, 1), log_std (0, ln 2), x (1, 0). u = (1, -0.5), so
  // log p = -0.5 (1 + 0.25) - ln 2 - log 2 pi; the entropy is ln 2 + (1 + log 2 pi).
  const double log_2pi = std::log(2 * std::numbers::pi);
  const Tensor64 mean = Tensor64::from_values(Shape{1, 2}, {0, 1});
  const Tensor64 log_std = Tensor64::from_values(Shape{1, 2}, {0, std::log(2.0)});
  const Tensor64 x = Tensor64::from_values(Shape{1, 2}, {1, 0});
  T64 t;
  const Var ls = t.leaf(log_std);
  const Var lp = gaussian_log_prob(t, t.leaf(mean), ls, x);
  CHECK(t.value(lp).shape() == Shape{1, 1});
  CHECK(t.value(lp)[0] == doctest::Approx(-0.625 - std::log(2.0) - log_2pi).epsilon(1e-14));
  CHECK(t.value(gaussian_entropy(t, ls))[0] ==
        doctest::Approx(std::log(2.0) + 1 + log_2pi).epsilon(1e-14));
  // The standard normal at 0 in one dimension: -0.5 log 2 pi; its entropy 0.5 (1 + log 2 pi).
  const Tensor64 zero = Tensor64::from_values(Shape{1, 1}, {0});
  T64 s;
  CHECK(s.value(gaussian_log_prob(s, s.leaf(zero), s.leaf(zero), zero))[0] ==
        doctest::Approx(-0.5 * log_2pi).epsilon(1e-14));
  CHECK(s.value(gaussian_entropy(s, s.leaf(zero)))[0] ==
        doctest::Approx(0.5 * (1 + log_2pi)).epsilon(1e-14));
}

TEST_CASE("the Gaussian log-density and entropy gradients match finite differences") {
  const Tensor64 mean = random_tensor(Shape{5, 3}, 71, -1, 1);
  const Tensor64 log_std = random_tensor(Shape{1, 3}, 72, -1, 0.5);
  const Tensor64 x = random_tensor(Shape{5, 3}, 73, -2, 2);
  check_gradient([&](T64& t, const V& v) { return gaussian_log_prob(t, v[0], v[1], x); },
                 {mean, log_std});
  check_gradient([](T64& t, const V& v) { return gaussian_entropy(t, v[0]); }, {log_std});
}

TEST_CASE("the fused Gaussian log-density equals the one composed of primitives") {
  const Tensor64 mean = random_tensor(Shape{4, 2}, 81, -1, 1);
  const Tensor64 log_std = random_tensor(Shape{1, 2}, 82, -1, 1);
  const Tensor64 x = random_tensor(Shape{4, 2}, 83, -2, 2);
  const Tensor64 dy = random_tensor(Shape{4, 1}, 84, -1, 1);
  auto run = [&](bool fused, Tensor64& dmean, Tensor64& dlog_std) {
    dmean = Tensor64(mean.shape());
    dlog_std = Tensor64(log_std.shape());
    T64 t;
    const Var m = t.leaf(mean, &dmean), ls = t.leaf(log_std, &dlog_std);
    Var y;
    if (fused) {
      y = gaussian_log_prob(t, m, ls, x);
    } else {
      // sum_j -0.5 ((x - mean) / e^log_std)^2 - log_std, minus A/2 log 2 pi.
      const Var u = div(t, sub(t, t.leaf(x), m), exp(t, ls));
      const Var terms = sub(t, mul_scalar(t, square(t, u), -0.5), ls);
      y = add_scalar(t, sum(t, terms, 1), -std::log(2 * std::numbers::pi));
    }
    const Tensor64 out = t.value(y);
    t.backward(y, dy);
    return out;
  };
  Tensor64 dm_fused, dls_fused, dm_composed, dls_composed;
  const Tensor64 fused = run(true, dm_fused, dls_fused);
  const Tensor64 composed = run(false, dm_composed, dls_composed);
  for (int64_t i = 0; i < fused.numel(); ++i)
    CHECK(fused[i] == doctest::Approx(composed[i]).epsilon(1e-13));
  for (int64_t i = 0; i < dm_fused.numel(); ++i)
    CHECK(dm_fused[i] == doctest::Approx(dm_composed[i]).epsilon(1e-13));
  for (int64_t i = 0; i < dls_fused.numel(); ++i)
    CHECK(dls_fused[i] == doctest::Approx(dls_composed[i]).epsilon(1e-13));
}

TEST_CASE("the Gaussian log-density refuses shapes that do not fit, naming them") {
  T64 t;
  const Tensor64 mean(Shape{3, 2}), log_std(Shape{1, 3}), x(Shape{3, 2});
  CHECK_THROWS_WITH_AS(gaussian_log_prob(t, t.leaf(mean), t.leaf(log_std), x),
                       doctest::Contains("log_std (1,3)"), std::exception);
}
