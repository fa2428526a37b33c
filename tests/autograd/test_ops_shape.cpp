#include "autograd/ops.hpp"
#include "grad_helpers.hpp"

using namespace orthorl;
using namespace orthorl::autograd;
using orthorl::testing::check_gradient;
using orthorl::testing::random_tensor;
using V = std::vector<Var>;
using T64 = Tape<double>;

TEST_CASE("shape op gradients match finite differences") {
  const auto x = random_tensor(Shape{2, 3, 4}, 31);
  check_gradient([](T64& t, const V& v) { return reshape(t, v[0], Shape{6, 4}); }, {x});
  check_gradient([](T64& t, const V& v) { return flatten(t, v[0]); }, {x});
  const auto a = random_tensor(Shape{3, 2}, 32), b = random_tensor(Shape{3, 5}, 33);
  check_gradient([](T64& t, const V& v) { return concat(t, v[0], v[1]); }, {a, b});
  check_gradient([](T64& t, const V& v) { return slice_rows(t, v[0], 1, 3); }, {b});
  static const int cols[3] = {4, 0, 2};
  check_gradient([](T64& t, const V& v) { return gather(t, v[0], cols); }, {b});
}

TEST_CASE("gather picks one column per row and rejects bad indices") {
  Tape<float> t;
  Tensor q = Tensor::from_values(Shape{2, 3}, {1, 2, 3, 4, 5, 6});
  const int good[2] = {2, 0}, bad[2] = {0, 3};
  Var y = gather(t, t.leaf(q), good);
  CHECK(t.value(y)[0] == 3.0f);
  CHECK(t.value(y)[1] == 4.0f);
  CHECK_THROWS_WITH_AS(gather(t, t.leaf(q), bad), doctest::Contains("index 3"),
                       std::invalid_argument);
  CHECK_THROWS_AS(slice_rows(t, t.leaf(q), 1, 5), std::invalid_argument);
  CHECK_THROWS_AS(reshape(t, t.leaf(q), Shape{4}), std::invalid_argument);
}

TEST_CASE("stop_gradient passes values and blocks gradients") {
  Tape<double> t;
  Tensor64 x = random_tensor(Shape{3}, 34), dx(Shape{3});
  Var v = t.leaf(x, &dx);
  // y = sum(x * stop(x)): dy/dx = stop(x) only, not 2x.
  Var y = sum(t, mul(t, v, stop_gradient(t, v)));
  t.backward(y);
  for (int i = 0; i < 3; ++i) CHECK(dx[i] == doctest::Approx(x[i]));
}
