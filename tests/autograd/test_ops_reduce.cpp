#include "autograd/ops.hpp"
#include "grad_helpers.hpp"

using namespace orthorl;
using namespace orthorl::autograd;
using orthorl::testing::check_gradient;
using orthorl::testing::random_tensor;
using V = std::vector<Var>;
using T64 = Tape<double>;

TEST_CASE("sum and mean gradients match finite differences, whole and along each axis") {
  for (const Shape& s : {Shape{4, 3}, Shape{1, 5}, Shape{6, 1}, Shape{2, 3, 2}}) {
    CAPTURE(s.str());
    const auto x = random_tensor(s, 11);
    check_gradient([](T64& t, const V& v) { return sum(t, v[0]); }, {x});
    check_gradient([](T64& t, const V& v) { return mean(t, v[0]); }, {x});
    check_gradient([](T64& t, const V& v) { return sum(t, v[0], 0); }, {x});
    check_gradient([](T64& t, const V& v) { return sum(t, v[0], 1); }, {x});
    check_gradient([](T64& t, const V& v) { return mean(t, v[0], 0); }, {x});
    check_gradient([](T64& t, const V& v) { return mean(t, v[0], 1); }, {x});
  }
}

TEST_CASE("axis reductions keep the reduced axis and reject other axes") {
  Tape<float> t;
  Tensor x(Shape{4, 3}, 1.0f);
  Var v = t.leaf(x);
  CHECK(t.value(sum(t, v, 0)).shape() == Shape{1, 3});
  CHECK(t.value(mean(t, v, 1)).shape() == Shape{4, 1});
  CHECK_THROWS_WITH_AS(sum(t, v, 2), doctest::Contains("axis 2"), std::invalid_argument);
}

TEST_CASE("max gives the maximum and the first argmax, and its gradient matches") {
  Tape<float> t;
  Tensor x = Tensor::from_values(Shape{2, 3}, {1, 5, 5, -2, -1, -3});
  Var m = max(t, t.leaf(x), 1);
  CHECK(t.value(m)[0] == 5.0f);
  CHECK(t.value(m)[1] == -1.0f);
  CHECK(t.indices(m)[0] == 1);  // first of the tied maxima
  CHECK(t.indices(m)[1] == 1);
  Var c = max(t, t.leaf(x), 0);
  CHECK(t.indices(c) == std::vector<int>{0, 0, 0});
  const auto r = random_tensor(Shape{5, 4}, 12);  // distinct values almost surely
  check_gradient([](T64& t, const V& v) { return max(t, v[0], 1); }, {r});
  check_gradient([](T64& t, const V& v) { return max(t, v[0], 0); }, {r});
}

TEST_CASE("softmax and log_softmax gradients match and rows normalise") {
  const auto x = random_tensor(Shape{4, 5}, 13, -3, 3);
  check_gradient([](T64& t, const V& v) { return softmax(t, v[0]); }, {x});
  check_gradient([](T64& t, const V& v) { return log_softmax(t, v[0]); }, {x});
  Tape<double> t;
  Var p = softmax(t, t.leaf(x));
  for (int r = 0; r < 4; ++r) CHECK(t.value(p).mat().row(r).sum() == doctest::Approx(1.0));
  // Stable for large logits.
  Tensor64 big = Tensor64::from_values(Shape{1, 2}, {1000.0, 0.0});
  Var lp = log_softmax(t, t.leaf(big));
  CHECK(t.value(lp)[0] == doctest::Approx(0.0));
  CHECK(t.value(lp)[1] == doctest::Approx(-1000.0));
}
