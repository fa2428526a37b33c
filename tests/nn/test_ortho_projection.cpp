#include <cmath>

#include "autograd/ops.hpp"
#include "module_grad.hpp"
#include "nn/linear.hpp"
#include "nn/optim.hpp"
#include "nn/ortho_projection.hpp"
#include "tensor/linalg.hpp"

using namespace orthorl;
using namespace orthorl::nn;
using orthorl::testing::check_module_gradient;
using orthorl::testing::random_tensor;

TEST_CASE("every init gives B^T B = I to 1e-12 in float64 and 1e-6 in float32") {
  for (auto init : {ProjectionInit::kQr, ProjectionInit::kSvd, ProjectionInit::kPolar}) {
    CAPTURE(to_string(init));
    for (int k : {1, 4, 32}) {
      Rng r(11), r32(11);
      OrthoProjectionT<double> p(64, k, ProjectionMode::kFixed, init, r);
      CHECK(p.orthonormality_error() < 1e-12);
      OrthoProjection p32(64, k, ProjectionMode::kFixed, init, r32);
      CHECK(p32.orthonormality_error() < 1e-6);
    }
  }
}

TEST_CASE("the three inits of one seed span one subspace and differ by a rotation of it") {
  // QR, SVD and polar orthonormalise the same Gaussian draw G, so each B spans col(G): the
  // projector B B^T is the same, and B_svd = B_qr R for an orthogonal k x k R that is not I.
  const int d = 64, k = 18;
  const auto draw = [&](ProjectionInit init) {
    Rng r(13);
    return linalg::Mat<double>(orthonormal_basis(d, k, init, r).mat());
  };
  const linalg::Mat<double> qr = draw(ProjectionInit::kQr);
  for (auto init : {ProjectionInit::kSvd, ProjectionInit::kPolar}) {
    CAPTURE(to_string(init));
    const linalg::Mat<double> b = draw(init);
    CHECK((b * b.transpose() - qr * qr.transpose()).cwiseAbs().maxCoeff() < 1e-12);
    const linalg::Mat<double> rot = qr.transpose() * b;
    CHECK((rot.transpose() * rot - linalg::Mat<double>::Identity(k, k)).cwiseAbs().maxCoeff() <
          1e-12);
    CHECK((b - qr).cwiseAbs().maxCoeff() > 0.1);
  }
}

TEST_CASE("the projection computes h = B^T z for each row and its gradient matches") {
  Rng rng(12);
  OrthoProjectionT<double> p(8, 3, ProjectionMode::kTrainable, ProjectionInit::kQr, rng);
  const Tensor64 z = random_tensor(Shape{5, 8}, 13);
  autograd::Tape<double> t;
  autograd::Var h = p.forward(t, t.leaf(z));
  const linalg::Mat<double> want = (p.basis.value.mat().transpose() * z.mat().transpose()).transpose();
  CHECK((t.value(h).mat() - want).cwiseAbs().maxCoeff() < 1e-14);
  check_module_gradient(p, z);  // dz and dB
  OrthoProjectionT<double> fixed(8, 3, ProjectionMode::kFixed, ProjectionInit::kSvd, rng, true);
  check_module_gradient(fixed, z);  // dz through B, and the LayerNorm after it
}

TEST_CASE("bad dimensions, modes, inits and bases are refused with what is accepted") {
  Rng rng(14);
  CHECK_THROWS_WITH_AS(OrthoProjection(16, 17, ProjectionMode::kFixed, ProjectionInit::kQr, rng),
                       doctest::Contains("k = 17 with D = 16; accepted: 1 <= k <= D"),
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(OrthoProjection(16, 0, ProjectionMode::kFixed, ProjectionInit::kQr, rng),
                       doctest::Contains("k = 0"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(parse_projection_mode("frozen"),
                       doctest::Contains("accepted: none, fixed, trainable, gaussian"),
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(parse_projection_init("cholesky"), doctest::Contains("qr, svd, polar"),
                       std::invalid_argument);
  Tensor b(Shape{4, 2}, 0.5f);  // columns of norm 1 but not orthogonal
  CHECK_THROWS_WITH_AS(OrthoProjection(b, ProjectionMode::kFixed),
                       doctest::Contains("not orthonormal"), std::invalid_argument);
  CHECK_NOTHROW(OrthoProjection(b, ProjectionMode::kGaussian));
}

TEST_CASE("mode none is the identity and gaussian B has unscaled standard normal entries") {
  Rng rng(15);
  OrthoProjection id(6, 6, ProjectionMode::kNone, ProjectionInit::kQr, rng);
  CHECK(id.out_features() == 6);
  int count = 0;
  id.for_each_param("", [&](const std::string&, Param&) { ++count; });
  CHECK(count == 0);
  OrthoProjectionT<double> g(512, 64, ProjectionMode::kGaussian, ProjectionInit::kQr, rng);
  CHECK(!g.basis.trainable);
  CHECK(g.basis.value.array().square().mean() == doctest::Approx(1.0).epsilon(0.02));
  CHECK(g.orthonormality_error() > 1.0);
}

TEST_CASE("a fixed B takes no gradient, no optimizer state and stays bit-identical") {
  Rng rng(16);
  Linear enc(4, 16, Init::kXavierUniform, rng);
  OrthoProjection proj(16, 3, ProjectionMode::kFixed, ProjectionInit::kQr, rng);
  Linear head(3, 2, Init::kXavierUniform, rng);
  const Tensor b0 = proj.basis.value;
  std::vector<Param*> params;
  for (auto* m : {&enc.weight, &enc.bias, &head.weight, &head.bias}) params.push_back(m);
  proj.for_each_param("", [&](const std::string&, Param& p) { params.push_back(&p); });
  Adam opt(params, AdamConfig{1e-2});
  CHECK(opt.params.size() == 4);  // B is not among the optimised parameters
  Tensor x(Shape{8, 4}), y(Shape{8, 2});
  for (int64_t i = 0; i < x.numel(); ++i) x[i] = float(rng.normal());
  for (int64_t i = 0; i < y.numel(); ++i) y[i] = float(rng.normal());
  autograd::Tape<float> t;
  const Tensor w0 = enc.weight.value;
  for (int step = 0; step < 50; ++step) {
    t.clear();
    zero_grad(params);
    autograd::Var out = head.forward(t, proj.forward(t, enc.forward(t, t.leaf(x))));
    t.backward(autograd::mse(t, out, t.leaf(y)));
    opt.step();
  }
  CHECK(proj.basis.value.identical(b0));
  CHECK(!enc.weight.value.identical(w0));  // the rest did train
}
