#include <cmath>

#include "module_grad.hpp"
#include "nn/sequential.hpp"
#include "tensor/linalg.hpp"

using namespace orthorl;
using namespace orthorl::nn;
using orthorl::testing::check_module_gradient;
using orthorl::testing::random_tensor;

TEST_CASE("Linear, MLP, LayerNorm and Conv2d gradients match finite differences") {
  Rng rng(1);
  LinearT<double> lin(5, 3, Init::kTorchDefault, rng);
  check_module_gradient(lin, random_tensor(Shape{4, 5}, 2));
  MLPT<double> mlp({3, 6, 6, 2}, Activation::kTanh, Init::kXavierUniform, rng);
  check_module_gradient(mlp, random_tensor(Shape{4, 3}, 3));
  MLPT<double> normed({3, 6, 6}, Activation::kTanh, Init::kXavierUniform, rng, 1.0, true, 1e-6);
  REQUIRE(normed.norms.size() == 2);
  check_module_gradient(normed, random_tensor(Shape{4, 3}, 7));
  LayerNormT<double> ln(6);
  ln.gamma.value = random_tensor(Shape{6}, 4, 0.5, 1.5);
  check_module_gradient(ln, random_tensor(Shape{3, 6}, 5));
  Conv2dT<double> conv(2, 3, 3, 1, 1, Init::kLecunNormal, rng);
  check_module_gradient(conv, random_tensor(Shape{2, 2, 4, 4}, 6));
}

TEST_CASE("Linear, Conv2d and LayerNorm built from given tensors compute with exactly those") {
  using autograd::Tape;
  const Tensor x = random_tensor(Shape{3, 5}, 21).cast<float>();
  const Tensor w = random_tensor(Shape{5, 4}, 22).cast<float>();
  const Tensor b = random_tensor(Shape{4}, 23).cast<float>();
  Linear lin = Linear::from_tensors(w, b);
  CHECK(lin.weight.value.identical(w));
  CHECK(lin.bias.value.identical(b));
  CHECK(lin.weight.grad.identical(Tensor(w.shape())));
  CHECK(lin.in_features() == 5);
  CHECK(lin.out_features() == 4);
  Tape<float> t;
  const Var y = lin.forward(t, t.leaf(x), true);
  CHECK(t.value(y).identical(t.value(autograd::linear(t, t.leaf(x), t.leaf(w), t.leaf(b), true))));

  const Tensor img = random_tensor(Shape{2, 3, 6, 6}, 24).cast<float>();
  const Tensor k = random_tensor(Shape{4, 3, 3, 2}, 25).cast<float>();
  const Tensor kb = random_tensor(Shape{4}, 26).cast<float>();
  Conv2d conv = Conv2d::from_tensors(k, kb, 2, 1);
  CHECK(conv.stride == 2);
  CHECK(conv.padding == 1);
  const Var z = conv.forward(t, t.leaf(img));
  CHECK(
      t.value(z).identical(t.value(autograd::conv2d(t, t.leaf(img), t.leaf(k), t.leaf(kb), 2, 1))));

  const Tensor g = random_tensor(Shape{5}, 27, 0.5, 1.5).cast<float>();
  const Tensor be = random_tensor(Shape{5}, 28).cast<float>();
  LayerNorm ln = LayerNorm::from_tensors(g, be, 1e-3);
  CHECK(ln.eps == 1e-3);
  const Var u = ln.forward(t, t.leaf(x));
  CHECK(t.value(u).identical(
      t.value(autograd::layer_norm(t, t.leaf(x), t.leaf(g), t.leaf(be), 1e-3))));

  // The modules train like constructed ones: gradients of every parameter and of x.
  auto lin64 =
      LinearT<double>::from_tensors(random_tensor(Shape{5, 4}, 29), random_tensor(Shape{4}, 30));
  check_module_gradient(lin64, random_tensor(Shape{3, 5}, 31));
  auto conv64 = Conv2dT<double>::from_tensors(random_tensor(Shape{2, 3, 3, 2}, 32),
                                              random_tensor(Shape{2}, 33), 1, 1);
  check_module_gradient(conv64, random_tensor(Shape{2, 3, 4, 4}, 34));
  auto ln64 = LayerNormT<double>::from_tensors(random_tensor(Shape{6}, 35, 0.5, 1.5),
                                               random_tensor(Shape{6}, 36));
  check_module_gradient(ln64, random_tensor(Shape{3, 6}, 37));
}

TEST_CASE("from_tensors refuses shapes that do not fit, naming the tensor and what is accepted") {
  const Tensor w(Shape{5, 4}), b4(Shape{4}), b5(Shape{5}), w3(Shape{5, 4, 1});
  CHECK_THROWS_WITH_AS(Linear::from_tensors(w, b5),
                       doctest::Contains("bias (5) for weight (5,4); accepted: (4)"),
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(Linear::from_tensors(w3, b4),
                       doctest::Contains("weight (5,4,1); accepted: (in, out)"),
                       std::invalid_argument);
  const Tensor k(Shape{4, 3, 3, 3}), k2(Shape{4, 3, 3});
  CHECK_THROWS_WITH_AS(Conv2d::from_tensors(k, b5),
                       doctest::Contains("bias (5) for weight (4,3,3,3); accepted: (4)"),
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(Conv2d::from_tensors(k2, b4), doctest::Contains("weight (4,3,3)"),
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(Conv2d::from_tensors(k, b4, 0, 0), doctest::Contains("stride 0"),
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(LayerNorm::from_tensors(b4, b5),
                       doctest::Contains("beta (5) for gamma (4); accepted: (4)"),
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(LayerNorm::from_tensors(w, w), doctest::Contains("gamma (5,4)"),
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(LayerNorm::from_tensors(b4, b4, 0.0), doctest::Contains("eps"),
                       std::invalid_argument);
}

TEST_CASE("Sequential composes a conv encoder and names parameters by position") {
  Rng rng(7);
  SequentialT<double> net;
  net.add(Conv2dT<double>(2, 3, 3, 1, 0, Init::kXavierUniform, rng))
      .add(ActivationLayer{Activation::kTanh})
      .add(FlattenLayer{})
      .add(LinearT<double>(3 * 2 * 2, 2, Init::kXavierUniform, rng));
  std::vector<std::string> names;
  net.for_each_param("net", [&](const std::string& n, ParamT<double>&) { names.push_back(n); });
  CHECK(names ==
        std::vector<std::string>{"net.0.weight", "net.0.bias", "net.3.weight", "net.3.bias"});
  check_module_gradient(net, random_tensor(Shape{2, 2, 4, 4}, 8));
}

TEST_CASE("initialisers have the documented scales") {
  Rng rng(9);
  Tensor64 w(Shape{256, 128});
  init_weight(w, Init::kXavierUniform, rng);
  const double a = std::sqrt(6.0 / 384);
  CHECK(w.array().abs().maxCoeff() <= a);
  CHECK(w.array().square().mean() == doctest::Approx(a * a / 3).epsilon(0.05));
  init_weight(w, Init::kLecunNormal, rng);
  CHECK(w.array().square().mean() == doctest::Approx(1.0 / 256).epsilon(0.05));
  init_weight(w, Init::kTorchDefault, rng);
  CHECK(w.array().abs().maxCoeff() <= 1.0 / 16);
  init_weight(w, Init::kOrthogonal, rng, 2.0);
  // (256, 128): orthogonal columns of norm 2.
  const linalg::Mat<double> g = w.mat().transpose() * w.mat();
  CHECK((g - 4.0 * linalg::Mat<double>::Identity(128, 128)).cwiseAbs().maxCoeff() < 1e-12);
  Tensor64 wide(Shape{4, 16});
  init_weight(wide, Init::kOrthogonal, rng);
  const linalg::Mat<double> gg = wide.mat() * wide.mat().transpose();
  CHECK((gg - linalg::Mat<double>::Identity(4, 4)).cwiseAbs().maxCoeff() < 1e-12);
  init_weight(w, Init::kZeros, rng);
  CHECK(w.array().abs().maxCoeff() == 0.0);
  CHECK_THROWS_WITH_AS(parse_init("he"), doctest::Contains("accepted: orthogonal"),
                       std::invalid_argument);
}
