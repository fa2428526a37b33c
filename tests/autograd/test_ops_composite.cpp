#include "autograd/ops.hpp"
#include "grad_helpers.hpp"

using namespace orthorl;
using namespace orthorl::autograd;
using orthorl::testing::check_gradient;
using orthorl::testing::random_tensor;
using V = std::vector<Var>;
using T64 = Tape<double>;

TEST_CASE("composite op gradients match finite differences") {
  const auto x = random_tensor(Shape{4, 3}, 61, -3, 3);
  const auto y = random_tensor(Shape{4, 3}, 62, -3, 3);
  check_gradient([](T64& t, const V& v) { return sigmoid(t, v[0]); }, {x});
  check_gradient([](T64& t, const V& v) { return mse(t, v[0], v[1]); }, {x, y});
  // Huber: differences on both sides of delta = 1, none at the switch point.
  auto p = x;
  for (int64_t i = 0; i < p.numel(); ++i)
    if (std::abs(std::abs(p[i] - y[i]) - 1.0) < 0.05) p[i] += 0.2;
  check_gradient([](T64& t, const V& v) { return huber(t, v[0], v[1], 1.0); }, {p, y});
  check_gradient([](T64& t, const V& v) { return entropy(t, v[0]); }, {x});
}

TEST_CASE("composite ops equal their closed forms") {
  Tape<double> t;
  Tensor64 x = Tensor64::from_values(Shape{3}, {-2.0, 0.0, 0.5});
  Tensor64 target = Tensor64::from_values(Shape{3}, {0.0, 0.0, 0.0});
  Var vx = t.leaf(x), vt = t.leaf(target);
  Var s = sigmoid(t, vx);
  for (int i = 0; i < 3; ++i) CHECK(t.value(s)[i] == doctest::Approx(1 / (1 + std::exp(-x[i]))));
  // Huber with delta 1: |d| = 2 -> 1.5, 0 -> 0, 0.5 -> 0.125; mean = 1.625 / 3.
  CHECK(t.value(huber(t, vx, vt, 1.0))[0] == doctest::Approx(1.625 / 3));
  CHECK(t.value(mse(t, vx, vt))[0] == doctest::Approx(4.25 / 3));
  Tensor64 uniform(Shape{1, 4}, 0.3);
  CHECK(t.value(entropy(t, t.leaf(uniform)))[0] == doctest::Approx(std::log(4.0)));
}
