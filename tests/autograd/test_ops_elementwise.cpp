#include "autograd/ops.hpp"
#include "grad_helpers.hpp"

using namespace orthorl;
using namespace orthorl::autograd;
using orthorl::testing::check_gradient;
using orthorl::testing::random_tensor;
using V = std::vector<Var>;
using T64 = Tape<double>;

TEST_CASE("binary op gradients match finite differences for every broadcast form") {
  const Shape a{3, 4};
  const std::vector<Shape> bs = {Shape{3, 4}, Shape{1}, Shape{1, 1}, Shape{4}, Shape{1, 4},
                                 Shape{3, 1}};
  int seed = 1;
  for (const Shape& b : bs) {
    CAPTURE(b.str());
    const auto x = random_tensor(a, seed++), y = random_tensor(b, seed++, 0.5, 2.0);
    check_gradient([](T64& t, const V& v) { return add(t, v[0], v[1]); }, {x, y});
    check_gradient([](T64& t, const V& v) { return sub(t, v[0], v[1]); }, {x, y});
    check_gradient([](T64& t, const V& v) { return mul(t, v[0], v[1]); }, {x, y});
    check_gradient([](T64& t, const V& v) { return div(t, v[0], v[1]); }, {x, y});
  }
}

TEST_CASE("broadcasting works on a single row and a single column") {
  // (1, 5) + (5): the row and scalar cases coincide in shape; (4, 1) + (4, 1) is elementwise.
  check_gradient([](T64& t, const V& v) { return mul(t, v[0], v[1]); },
                 {random_tensor(Shape{1, 5}, 1), random_tensor(Shape{5}, 2)});
  check_gradient([](T64& t, const V& v) { return div(t, v[0], v[1]); },
                 {random_tensor(Shape{4, 1}, 3), random_tensor(Shape{4, 1}, 4, 0.5, 2)});
}

TEST_CASE("incompatible broadcast shapes are refused with both shapes named") {
  Tape<float> t;
  Tensor a(Shape{3, 4}), b(Shape{5});
  Var va = t.leaf(a), vb = t.leaf(b);
  CHECK_THROWS_WITH_AS(add(t, va, vb), doctest::Contains("(3,4) and (5)"), std::invalid_argument);
  Tensor c(Shape{3, 2});
  CHECK_THROWS_WITH_AS(minimum(t, va, t.leaf(c)), doctest::Contains("minimum"),
                       std::invalid_argument);
}

TEST_CASE("minimum and maximum route the gradient to the selected input") {
  const auto x = random_tensor(Shape{4, 3}, 5);
  auto y = random_tensor(Shape{4, 3}, 6);
  for (int64_t i = 0; i < y.numel(); ++i)
    if (std::abs(y[i] - x[i]) < 0.1) y[i] = x[i] + 0.3;  // away from ties
  check_gradient([](T64& t, const V& v) { return minimum(t, v[0], v[1]); }, {x, y});
  check_gradient([](T64& t, const V& v) { return maximum(t, v[0], v[1]); }, {x, y});
}

TEST_CASE("unary op gradients match finite differences") {
  const Shape s{5, 3};
  const auto x = random_tensor(s, 7, -2, 2, 0.1);     // away from 0 (relu, abs kinks)
  const auto pos = random_tensor(s, 8, 0.2, 3.0);     // log, sqrt
  check_gradient([](T64& t, const V& v) { return neg(t, v[0]); }, {x});
  check_gradient([](T64& t, const V& v) { return add_scalar(t, v[0], 2.5); }, {x});
  check_gradient([](T64& t, const V& v) { return mul_scalar(t, v[0], -1.5); }, {x});
  check_gradient([](T64& t, const V& v) { return relu(t, v[0]); }, {x});
  check_gradient([](T64& t, const V& v) { return tanh(t, v[0]); }, {x});
  check_gradient([](T64& t, const V& v) { return exp(t, v[0]); }, {x});
  check_gradient([](T64& t, const V& v) { return log(t, v[0]); }, {pos});
  check_gradient([](T64& t, const V& v) { return square(t, v[0]); }, {x});
  check_gradient([](T64& t, const V& v) { return sqrt(t, v[0]); }, {pos});
  check_gradient([](T64& t, const V& v) { return abs(t, v[0]); }, {x});
  auto c = x;
  for (int64_t i = 0; i < c.numel(); ++i)
    if (std::abs(std::abs(c[i]) - 1.0) < 0.05) c[i] *= 1.2;  // away from the clamp bounds
  check_gradient([](T64& t, const V& v) { return clamp(t, v[0], -1.0, 1.0); }, {c});
}

TEST_CASE("clamp passes the gradient at both bounds and blocks it outside, like torch.clamp") {
  Tape<float> t;
  Tensor x = Tensor::from_values(Shape{6}, {-1.0f, 1.0f, -1.5f, 1.5f, 0.25f, -0.999f}),
         dx(Shape{6});
  Var y = clamp(t, t.leaf(x, &dx), -1.0, 1.0);
  t.backward(sum(t, y));
  const std::vector<float> expected = {1, 1, 0, 0, 1, 1};
  for (int i = 0; i < 6; ++i) CHECK(dx[i] == expected[i]);
  CHECK(t.value(y)[2] == -1.0f);
  CHECK(t.value(y)[3] == 1.0f);
  // lo == hi: only x equal to the bound passes the gradient.
  Tape<double> t64;
  Tensor64 z = Tensor64::from_values(Shape{3}, {0.5, 0.4, 0.6}), dz(Shape{3});
  t64.backward(sum(t64, clamp(t64, t64.leaf(z, &dz), 0.5, 0.5)));
  CHECK(dz[0] == 1.0);
  CHECK(dz[1] == 0.0);
  CHECK(dz[2] == 0.0);
}

TEST_CASE("relu forward and backward by hand") {
  Tape<float> t;
  Tensor x = Tensor::from_values(Shape{4}, {-1.0f, 0.5f, 2.0f, -0.1f}), dx(Shape{4});
  Var y = sum(t, relu(t, t.leaf(x, &dx)));
  CHECK(t.value(y)[0] == doctest::Approx(2.5));
  t.backward(y);
  CHECK(dx[0] == 0.0f);
  CHECK(dx[1] == 1.0f);
  CHECK(dx[2] == 1.0f);
  CHECK(dx[3] == 0.0f);
}
