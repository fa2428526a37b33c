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

// Every binary elementwise op, for one gradcheck line per broadcast case.
const std::vector<std::pair<const char*, Var (*)(T64&, Var, Var)>> kBinaryOps = {
    {"add", add<double>}, {"sub", sub<double>},         {"mul", mul<double>},
    {"div", div<double>}, {"minimum", minimum<double>}, {"maximum", maximum<double>}};

TEST_CASE("every binary op broadcasts either operand by NumPy's rule, gradients included") {
  // a in +-[0.2, 1], b in [-0.15, 0.15] + 1.5 for div: no ties for minimum and maximum, no zero
  // divisor, and both inputs selected somewhere.
  const std::vector<std::pair<Shape, Shape>> cases = {
      {Shape{1}, Shape{3, 4}},       {Shape{4}, Shape{3, 4}},
      {Shape{3, 1}, Shape{3, 4}},    {Shape{1, 4}, Shape{3, 4}},
      {Shape{3, 1}, Shape{1, 4}},    {Shape{2, 3, 4}, Shape{3, 1}},
      {Shape{2, 1, 4}, Shape{3, 1}}, {Shape{2, 3, 4}, Shape{3, 4}},
      {Shape{4}, Shape{3, 1}},       {Shape{2, 1, 3, 1}, Shape{4, 1, 2}}};
  int seed = 11;
  for (const auto& [sa, sb] : cases) {
    for (const auto& [name, op] : kBinaryOps) {
      CAPTURE(name);
      CAPTURE(sa.str());
      CAPTURE(sb.str());
      const bool divides = std::string(name) == "div";
      const auto x = random_tensor(sa, seed++, -1, 1, 0.2);
      auto y = random_tensor(sb, seed++, -0.15, 0.15);
      if (divides) y.array() += 1.5;
      check_gradient([op](T64& t, const V& v) { return op(t, v[0], v[1]); }, {x, y});
      check_gradient([op](T64& t, const V& v) { return op(t, v[1], v[0]); }, {x, y});
    }
  }
}

TEST_CASE("a rank-1 (N) and an (N, 1) combine as one column of N values, in either order") {
  int seed = 41;
  for (const auto& [name, op] : kBinaryOps) {
    CAPTURE(name);
    const auto x = random_tensor(Shape{5}, seed++, -1, 1, 0.2);
    const auto y = random_tensor(Shape{5, 1}, seed++, 1.35, 1.65);
    check_gradient([op](T64& t, const V& v) { return op(t, v[0], v[1]); }, {x, y});
    check_gradient([op](T64& t, const V& v) { return op(t, v[1], v[0]); }, {x, y});
    // Shapes, and that element i meets element i (not an outer product).
    T64 t;
    const Var a = t.leaf(x), b = t.leaf(y);
    const Var ab = op(t, a, b), ba = op(t, b, a);
    CHECK(t.value(ab).shape() == Shape{5, 1});
    CHECK(t.value(ba).shape() == Shape{5, 1});
    T64 ref;
    Tensor64 col = x;
    col.reshape(Shape{5, 1});
    CHECK(t.value(ab).identical(ref.value(op(ref, ref.leaf(col), ref.leaf(y)))));
  }
}

TEST_CASE("broadcast result shapes follow the documented rule") {
  auto shape_of = [](const Shape& sa, const Shape& sb) {
    Tape<float> t;
    const Tensor a(sa), b(sb);
    return t.value(add(t, t.leaf(a), t.leaf(b))).shape();
  };
  CHECK(shape_of(Shape{3, 4}, Shape{4}) == Shape{3, 4});
  CHECK(shape_of(Shape{4}, Shape{3, 4}) == Shape{3, 4});
  CHECK(shape_of(Shape{3, 1}, Shape{1, 4}) == Shape{3, 4});
  CHECK(shape_of(Shape{2, 3, 4}, Shape{3, 1}) == Shape{2, 3, 4});
  CHECK(shape_of(Shape{6}, Shape{6, 1}) == Shape{6, 1});
  CHECK(shape_of(Shape{6}, Shape{2, 6, 1}) == Shape{2, 6, 1});
  CHECK(shape_of(Shape{4}, Shape{3, 1}) == Shape{3, 4});  // M != N: NumPy's outer form
  CHECK(shape_of(Shape{4}, Shape{1, 4}) == Shape{1, 4});
  CHECK(shape_of(Shape{4}, Shape{1}) == Shape{4});
  CHECK(shape_of(Shape{1}, Shape{1, 1}) == Shape{1, 1});
}

TEST_CASE("the PPO clipped surrogate takes a ratio of (N) or (N, 1) with advantages (N, 1)") {
  // L = mean min(r A, clamp(r, 0.8, 1.2) A); r away from the clip bounds.
  auto surrogate = [](T64& t, const V& v) {
    const Var unclipped = mul(t, v[0], v[1]);
    const Var clipped = mul(t, clamp(t, v[0], 0.8, 1.2), v[1]);
    return mean(t, minimum(t, unclipped, clipped));
  };
  auto ratio = random_tensor(Shape{8}, 51, 0.6, 1.4);
  for (int64_t i = 0; i < ratio.numel(); ++i)
    if (std::abs(ratio[i] - 0.8) < 0.03 || std::abs(ratio[i] - 1.2) < 0.03) ratio[i] = 1.0;
  const auto adv = random_tensor(Shape{8, 1}, 52, -1, 1, 0.1);
  check_gradient(surrogate, {ratio, adv});
  Tensor64 ratio_col = ratio;
  ratio_col.reshape(Shape{8, 1});
  check_gradient(surrogate, {ratio_col, adv});
}

TEST_CASE("incompatible broadcast shapes are refused with both shapes named") {
  Tape<float> t;
  Tensor a(Shape{3, 4}), b(Shape{5});
  Var va = t.leaf(a), vb = t.leaf(b);
  CHECK_THROWS_WITH_AS(add(t, va, vb), doctest::Contains("(3,4) and (5)"), std::invalid_argument);
  Tensor c(Shape{3, 2});
  CHECK_THROWS_WITH_AS(minimum(t, va, t.leaf(c)), doctest::Contains("minimum: (3,4) and (3,2)"),
                       std::invalid_argument);
  // (N) against (N, 2): the trailing extents N and 2 differ, and only (N, 1) is a column.
  Tensor d(Shape{3}), e(Shape{3, 2});
  CHECK_THROWS_WITH_AS(maximum(t, t.leaf(d), t.leaf(e)),
                       doctest::Contains("maximum: (3) and (3,2)"), std::invalid_argument);
  Tensor f(Shape{2, 3, 4}), g(Shape{2, 4});
  CHECK_THROWS_WITH_AS(div(t, t.leaf(f), t.leaf(g)), doctest::Contains("div: (2,3,4) and (2,4)"),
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
