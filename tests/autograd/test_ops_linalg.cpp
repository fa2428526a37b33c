#include "autograd/ops.hpp"
#include "grad_helpers.hpp"

using namespace orthorl;
using namespace orthorl::autograd;
using orthorl::testing::check_gradient;
using orthorl::testing::random_tensor;
using V = std::vector<Var>;
using T64 = Tape<double>;

TEST_CASE("matmul gradient matches finite differences for all transpose variants") {
  const int n = 3, k = 4, m = 2;
  const auto a = random_tensor(Shape{n, k}, 21), at = random_tensor(Shape{k, n}, 22);
  const auto b = random_tensor(Shape{k, m}, 23), bt = random_tensor(Shape{m, k}, 24);
  check_gradient([](T64& t, const V& v) { return matmul(t, v[0], v[1]); }, {a, b});
  check_gradient([](T64& t, const V& v) { return matmul(t, v[0], v[1], false, true); }, {a, bt});
  check_gradient([](T64& t, const V& v) { return matmul(t, v[0], v[1], true, false); }, {at, b});
  check_gradient([](T64& t, const V& v) { return matmul(t, v[0], v[1], true, true); }, {at, bt});
  // Edge shapes: a single row, a single inner dimension (a rank-1 bottleneck).
  check_gradient([](T64& t, const V& v) { return matmul(t, v[0], v[1]); },
                 {random_tensor(Shape{1, 5}, 25), random_tensor(Shape{5, 3}, 26)});
  check_gradient([](T64& t, const V& v) { return matmul(t, v[0], v[1]); },
                 {random_tensor(Shape{4, 1}, 27), random_tensor(Shape{1, 3}, 28)});
}

TEST_CASE("matmul forward equals the product computed by hand") {
  Tape<float> t;
  Tensor a = Tensor::from_values(Shape{2, 2}, {1, 2, 3, 4});
  Tensor b = Tensor::from_values(Shape{2, 1}, {5, 6});
  Var y = matmul(t, t.leaf(a), t.leaf(b));
  CHECK(t.value(y)[0] == 17.0f);
  CHECK(t.value(y)[1] == 39.0f);
}

TEST_CASE("matmul with mismatched inner dimensions names the op and the shapes") {
  Tape<float> t;
  Tensor a(Shape{3, 4}), b(Shape{5, 2});
  CHECK_THROWS_WITH_AS(matmul(t, t.leaf(a), t.leaf(b)),
                       "matmul: (3,4) x (5,2): inner dimensions differ (4 vs 5)",
                       std::invalid_argument);
  Tensor c(Shape{4});
  CHECK_THROWS_WITH_AS(matmul(t, t.leaf(a), t.leaf(c)), doctest::Contains("rank 2"),
                       std::invalid_argument);
}
