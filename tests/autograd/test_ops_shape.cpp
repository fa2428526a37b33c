#include "autograd/ops.hpp"
#include "grad_helpers.hpp"
#include "tensor/gemm.hpp"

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
  check_gradient(
      [](T64& t, const V& v) {
        return permute(t, v[0], {0, 3, 1, 2});
      },
      {random_tensor(Shape{2, 3, 4, 5}, 35)});
  check_gradient([](T64& t, const V& v) { return permute(t, v[0], {2, 0, 1}); }, {x});
  check_gradient(
      [](T64& t, const V& v) {
        return permute(t, v[0], {1, 0});
      },
      {random_tensor(Shape{3, 5}, 36)});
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

TEST_CASE("permute turns HWC observations into the CHW layout conv2d takes") {
  // x (N, H, W, C) with x[n, h, w, c] = 1000 n + 100 h + 10 w + c.
  const int n = 2, h = 3, w = 4, c = 5;
  Tensor x(Shape{n, h, w, c});
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < h; ++b)
      for (int d = 0; d < w; ++d)
        for (int e = 0; e < c; ++e)
          x[((a * h + b) * w + d) * c + e] = 1000 * a + 100 * b + 10 * d + e;
  Tape<float> t;
  const Tensor& y = t.value(permute(t, t.leaf(x), {0, 3, 1, 2}));
  REQUIRE(y.shape() == Shape{n, c, h, w});
  for (int a = 0; a < n; ++a)
    for (int e = 0; e < c; ++e)
      for (int b = 0; b < h; ++b)
        for (int d = 0; d < w; ++d)
          CHECK(y[((a * c + e) * h + b) * w + d] == 1000 * a + 100 * b + 10 * d + e);
}

TEST_CASE("permute of a batch it cuts into blocks is the same copy at 1 and 2 threads") {
  // (N, H, W, C) -> (N, C, H, W) past kStreamSplitElements, forward and backward (dx gets dy
  // moved back, added to what dx held).
  const int n = 401, h = 10, w = 10, c = 4;
  REQUIRE(stream_blocks(int64_t(n) * h * w * c) > 1);
  Rng rng(8);
  Tensor x(Shape{n, h, w, c}), dy(Shape{n, c, h, w}), dx0(x.shape());
  for (Tensor* v : {&x, &dy, &dx0})
    for (int64_t i = 0; i < v->numel(); ++i) (*v)[i] = float(rng.uniform(-1, 1));
  for (int threads : {1, 2}) {
    CAPTURE(threads);
    const GemmThreadsScope scope(threads);
    Tensor dx = dx0;
    Tape<float> t;
    Var y = permute(t, t.leaf(x, &dx), {0, 3, 1, 2});
    t.backward(y, dy);
    int64_t wrong = 0;
    for (int a = 0; a < n; ++a)
      for (int e = 0; e < c; ++e)
        for (int b = 0; b < h; ++b)
          for (int d = 0; d < w; ++d) {
            const int64_t iy = ((int64_t(a) * c + e) * h + b) * w + d;
            const int64_t ix = ((int64_t(a) * h + b) * w + d) * c + e;
            wrong += t.value(y)[iy] != x[ix];
            wrong += dx[ix] != dx0[ix] + dy[iy];
          }
    CHECK(wrong == 0);
  }
  // An empty batch is an empty copy.
  Tape<float> t;
  const Tensor empty(Shape{0, h, w, c});
  Var e = permute(t, t.leaf(empty), {0, 3, 1, 2});
  CHECK(t.value(e).shape() == Shape{0, c, h, w});
}

TEST_CASE("permute refuses axes that are not a permutation of the input's axes, naming them") {
  Tape<float> t;
  Tensor x(Shape{2, 3, 4});
  CHECK_THROWS_WITH_AS(permute(t, t.leaf(x), {0, 2, 2}),
                       doctest::Contains("permute: axes {0,2,2} for (2,3,4)"),
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(permute(t, t.leaf(x), {0, 1}),
                       doctest::Contains("each of 0..2 exactly once"), std::invalid_argument);
  CHECK_THROWS_AS(permute(t, t.leaf(x), {0, 1, 3}), std::invalid_argument);
  CHECK_THROWS_AS(permute(t, t.leaf(x), {0, 1, -1}), std::invalid_argument);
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
