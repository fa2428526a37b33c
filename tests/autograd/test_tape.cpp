#include "autograd/ops.hpp"
#include "grad_helpers.hpp"

using namespace orthorl;
using namespace orthorl::autograd;
using orthorl::testing::random_tensor;

// Whether tape.leaf takes an argument of type V, with and without a gradient accumulator.
template <typename V>
constexpr bool leaf_accepts = requires(Tape<float>& t, V&& v, Tensor* g) {
  t.leaf(std::forward<V>(v));
  t.leaf(std::forward<V>(v), g);
};

TEST_CASE("leaf refuses a temporary at compile time and refers to a named tensor's storage") {
  static_assert(leaf_accepts<Tensor&>);
  static_assert(leaf_accepts<const Tensor&>);
  static_assert(!leaf_accepts<Tensor>);
  static_assert(!leaf_accepts<Tensor&&>);
  static_assert(!leaf_accepts<const Tensor&&>);
  static_assert(!leaf_accepts<const Tensor>);
  Tape<float> t;
  const Tensor x(Shape{3}, 1.0f);
  CHECK(t.value(t.leaf(x)).data() == x.data());
}

TEST_CASE("a Var used by several ops accumulates every path's gradient") {
  // y = sum(x * x + 3 x + tanh(x)): dy/dx = 2x + 3 + 1 - tanh^2(x).
  Tape<double> t;
  Tensor64 x = random_tensor(Shape{2, 3}, 71), dx(Shape{2, 3});
  Var v = t.leaf(x, &dx);
  Var y = sum(t, add(t, add(t, mul(t, v, v), mul_scalar(t, v, 3.0)), tanh(t, v)));
  t.backward(y);
  for (int i = 0; i < 6; ++i) {
    const double th = std::tanh(x[i]);
    CHECK(dx[i] == doctest::Approx(2 * x[i] + 3 + 1 - th * th).epsilon(1e-12));
  }
}

TEST_CASE("running backward twice on the same tape gives identical bits") {
  Tape<float> t;
  Tensor x(Shape{4, 5}), w(Shape{5, 3}), dw(Shape{5, 3});
  Rng r(72);
  for (int64_t i = 0; i < x.numel(); ++i) x[i] = float(r.normal());
  for (int64_t i = 0; i < w.numel(); ++i) w[i] = float(r.normal());
  Var loss = mean(t, square(t, tanh(t, matmul(t, t.leaf(x), t.leaf(w, &dw)))));
  t.backward(loss);
  const Tensor first = dw;
  dw.zero();
  t.backward(loss);
  CHECK(dw.identical(first));
}

TEST_CASE("a reused gradient buffer is written by its first contribution, never read stale") {
  // backward() does not zero intermediate gradients: a product that reaches one first writes
  // it, every other contribution adds (relu through grad(), which zeroes it first when nothing
  // reached it, or a product that comes second), and a node nothing reached reads as zero. Each
  // step on a reused tape, whose buffers hold the last step's gradients, must equal a fresh
  // tape's, with the product reaching a's gradient first and second (the op pushed last is the
  // sweep's first).
  Tensor64 x(Shape{4, 3}), w(Shape{3, 2}, 0.5), dx(Shape{4, 3}), dw(Shape{3, 2});
  bool product_first = true;
  auto step = [&](Tape<double>& t, unsigned seed, Tensor64* a_grad, Tensor64* unused_grad) {
    Rng r(seed);
    for (int64_t i = 0; i < x.numel(); ++i) x[i] = r.normal();
    dx.zero();
    dw.zero();
    Var a = tanh(t, t.leaf(x, &dx));
    Var unused = exp(t, a);  // requires grad, but the loss does not use it
    auto product_term = [&] { return sum(t, square(t, matmul(t, a, t.leaf(w, &dw)))); };
    Var first = product_first ? sum(t, relu(t, a)) : product_term();
    Var second = product_first ? product_term() : sum(t, relu(t, a));
    t.backward(add(t, first, second));
    *a_grad = t.grad(a);
    *unused_grad = t.grad(unused);
  };
  for (bool order : {true, false}) {
    product_first = order;
    CAPTURE(product_first);
    Tape<double> reused;
    Tensor64 a_grad, unused_grad;
    step(reused, 81, &a_grad, &unused_grad);
    for (unsigned seed : {82u, 83u}) {
      reused.clear();
      step(reused, seed, &a_grad, &unused_grad);
      const Tensor64 dx_reused = dx, dw_reused = dw;
      Tape<double> fresh;
      Tensor64 a_fresh, unused_fresh;
      step(fresh, seed, &a_fresh, &unused_fresh);
      CHECK(a_grad.identical(a_fresh));
      CHECK(dx_reused.identical(dx));
      CHECK(dw_reused.identical(dw));
      CHECK(unused_grad.identical(Tensor64(Shape{4, 3})));
    }
    // Both contributions reached a: d/da [relu(a) + (a w)^2] = [a > 0] + 2 (a w) w^T.
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 3; ++c) {
        double aw2 = 0;
        for (int j = 0; j < 2; ++j) {
          double aw = 0;
          for (int q = 0; q < 3; ++q) aw += std::tanh(x.at(r, q)) * w.at(q, j);
          aw2 += 2 * aw * w.at(c, j);
        }
        CHECK(a_grad.at(r, c) == doctest::Approx((std::tanh(x.at(r, c)) > 0) + aw2));
      }
  }
}

TEST_CASE("clear keeps node buffers so a repeated forward reuses the same storage") {
  Tape<float> t;
  Tensor x(Shape{8, 8}, 0.5f);
  Var y = tanh(t, t.leaf(x));
  const float* p = t.value(y).data();
  t.clear();
  Var y2 = tanh(t, t.leaf(x));
  CHECK(t.value(y2).data() == p);
  CHECK(t.size() == 2);
}

TEST_CASE("a node that requires grad without a backward routine fails loudly, naming the op") {
  Tape<float> t;
  Tensor x(Shape{2}, 1.0f), dx(Shape{2});
  Var v = t.leaf(x, &dx);
  Node<float>& n = t.push("mystery", {v});
  n.value.resize(Shape{1});
  n.value[0] = 1.0f;
  CHECK_THROWS_WITH_AS(t.backward(Var{t.size() - 1}), doctest::Contains("'mystery'"),
                       std::logic_error);
}

TEST_CASE("backward refuses non-scalar losses without a seed and losses without parameters") {
  Tape<float> t;
  Tensor x(Shape{2}, 1.0f), dx(Shape{2});
  Var v = tanh(t, t.leaf(x, &dx));
  CHECK_THROWS_WITH_AS(t.backward(v), doctest::Contains("scalar"), std::invalid_argument);
  Var c = sum(t, t.leaf(x));
  CHECK_THROWS_WITH_AS(t.backward(c), doctest::Contains("requires grad"), std::invalid_argument);
  CHECK_THROWS_AS(t.value(Var{99}), std::invalid_argument);
}

TEST_CASE("the tape prints each node with its op, inputs and shape, and as Graphviz dot") {
  Tape<float> t;
  Tensor x(Shape{2, 3}), w(Shape{3, 4}), dw(Shape{3, 4});
  Var vx = t.leaf(x, nullptr, "x");
  Var vw = t.leaf(w, &dw, "W");
  relu(t, matmul(t, vx, vw));
  const std::string s = t.str();
  CHECK(s.find("matmul") != std::string::npos);
  CHECK(s.find("0,1") != std::string::npos);
  CHECK(s.find("(2,4)") != std::string::npos);
  CHECK(s.find("W") != std::string::npos);
  const std::string d = t.dot();
  CHECK(d.find("n0 -> n2") != std::string::npos);
  CHECK(d.find("n2 -> n3") != std::string::npos);
}

TEST_CASE("gradcheck catches a wrong gradient") {
  // An op with a deliberately wrong backward (dx += 2 dy for y = x) must fail the check.
  auto wrong = [](Tape<double>& t, const std::vector<Var>& v) {
    Node<double>& n = t.push("wrong_identity", {v[0]});
    n.value = t.value(v[0]);
    n.backward = [](Tape<double>& t, Node<double>& n) {
      t.grad({n.in[0]}).array() += 2.0 * n.grad.array();
    };
    return Var{t.size() - 1};
  };
  const auto r = gradcheck(wrong, {random_tensor(Shape{3}, 73)});
  CHECK(!r.ok);
  CHECK(r.max_error > 0.3);
}
