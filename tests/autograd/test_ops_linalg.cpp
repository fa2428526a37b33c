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

TEST_CASE("linear gradient matches finite differences, with and without relu") {
  const int n = 4, i = 3, o = 5;
  const auto x = random_tensor(Shape{n, i}, 31), w = random_tensor(Shape{i, o}, 32);
  const auto b = random_tensor(Shape{o}, 33);
  // relu's kink: every pre-activation of these inputs is far from 0 next to the difference step.
  const MatrixRM<double> pre = (x.mat() * w.mat()).rowwise() + b.mat().row(0);
  REQUIRE(pre.cwiseAbs().minCoeff() > 1e-3);
  REQUIRE((pre.array() < 0).any());
  check_gradient([](T64& t, const V& v) { return linear(t, v[0], v[1], v[2]); }, {x, w, b});
  check_gradient([](T64& t, const V& v) { return linear(t, v[0], v[1], v[2], true); }, {x, w, b});
}

TEST_CASE("linear gives the bits of matmul, add and relu composed, in float32 on the kernel") {
  // Shapes that take gemm's AVX-512 kernel with row and column edges.
  const int n = 37, i = 45, o = 70;
  Rng rng(5);
  auto uniform = [&](const Shape& s) {
    Tensor v(s);
    for (int64_t e = 0; e < v.numel(); ++e) v[e] = float(rng.uniform(-1, 1));
    return v;
  };
  const Tensor x = uniform(Shape{n, i}), w = uniform(Shape{i, o}), b = uniform(Shape{o});
  const Tensor seed = uniform(Shape{n, o});
  for (bool relu_on : {false, true}) {
    CAPTURE(relu_on);
    Tensor dx[2], dw[2], db[2], y[2];
    for (int fused = 0; fused < 2; ++fused) {
      dx[fused] = Tensor(x.shape());
      dw[fused] = Tensor(w.shape());
      db[fused] = Tensor(b.shape());
      Tape<float> t;
      Var xv = t.leaf(x, &dx[fused]), wv = t.leaf(w, &dw[fused]), bv = t.leaf(b, &db[fused]);
      Var out = fused ? linear(t, xv, wv, bv, relu_on) : add(t, matmul(t, xv, wv), bv);
      if (!fused && relu_on) out = relu(t, out);
      t.backward(out, seed);
      y[fused] = t.value(out);
    }
    auto same = [](const Tensor& a, const Tensor& c) {
      return std::equal(a.data(), a.data() + a.numel(), c.data());
    };
    CHECK(same(y[0], y[1]));
    CHECK(same(dx[0], dx[1]));
    CHECK(same(dw[0], dw[1]));
    CHECK(same(db[0], db[1]));
  }
}

TEST_CASE("linear reads an (N, ...) input as its flatten, bit for bit, gradients included") {
  Rng rng(93);
  Tensor x(Shape{64, 4, 3, 5}), w(Shape{60, 7}), b(Shape{7}), r(Shape{64, 7});
  for (Tensor* v : {&x, &w, &b, &r})
    for (int64_t i = 0; i < v->numel(); ++i) (*v)[i] = float(rng.uniform(-1, 1));
  std::vector<Tensor> out;
  for (bool flat : {true, false}) {
    Tensor dx(x.shape()), dw(w.shape()), db(b.shape());
    Tape<float> t;
    Var xv = tanh(t, t.leaf(x, &dx));  // an intermediate, as the conv's output in the encoder
    Var y = linear(t, flat ? flatten(t, xv) : xv, t.leaf(w, &dw), t.leaf(b, &db), true);
    t.backward(y, r);
    const Tensor* parts[] = {&t.value(y), &dx, &dw, &db};
    for (const Tensor* v : parts) out.push_back(*v);
  }
  for (size_t i = 0; i < 4; ++i) CHECK(out[i].identical(out[i + 4]));
}

TEST_CASE("linear names its shapes when they do not chain") {
  Tape<float> t;
  Tensor x(Shape{3, 4}), w(Shape{4, 2}), b(Shape{3});
  CHECK_THROWS_WITH_AS(
      linear(t, t.leaf(x), t.leaf(w), t.leaf(b)),
      "linear: x (3,4), w (4,2), b (3); accepted: x (N,I) or (N,...) of I per row, w (I,O), b (O)",
      std::invalid_argument);
}
