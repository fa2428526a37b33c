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
  LayerNormT<double> ln(6);
  ln.gamma.value = random_tensor(Shape{6}, 4, 0.5, 1.5);
  check_module_gradient(ln, random_tensor(Shape{3, 6}, 5));
  Conv2dT<double> conv(2, 3, 3, 1, 1, Init::kLecunNormal, rng);
  check_module_gradient(conv, random_tensor(Shape{2, 2, 4, 4}, 6));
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
  CHECK(names == std::vector<std::string>{"net.0.weight", "net.0.bias", "net.3.weight",
                                          "net.3.bias"});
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
