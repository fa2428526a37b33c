#include <cmath>

#include "module_grad.hpp"
#include "nn/optim.hpp"

using namespace orthorl;
using namespace orthorl::nn;

namespace {
// Reference Adam and RAdam in float64, written from the update equations (PyTorch's docs).
struct RefAdam {
  double lr = 0, b1 = 0.9, b2 = 0.999, eps = 1e-8;
  bool radam = false;
  std::vector<double> m, v;
  int t = 0;
  void step(std::vector<double>& w, const std::vector<double>& g) {
    if (m.empty()) m.assign(w.size(), 0), v.assign(w.size(), 0);
    ++t;
    for (size_t i = 0; i < w.size(); ++i) {
      m[i] = b1 * m[i] + (1 - b1) * g[i];
      v[i] = b2 * v[i] + (1 - b2) * g[i] * g[i];
      const double mhat = m[i] / (1 - std::pow(b1, t));
      const double vhat = v[i] / (1 - std::pow(b2, t));
      if (!radam) {
        w[i] -= lr * mhat / (std::sqrt(vhat) + eps);
        continue;
      }
      const double rinf = 2 / (1 - b2) - 1;
      const double rt = rinf - 2 * t * std::pow(b2, t) / (1 - std::pow(b2, t));
      if (rt > 5) {
        const double r = std::sqrt((rt - 4) * (rt - 2) * rinf / ((rinf - 4) * (rinf - 2) * rt));
        const double l = std::sqrt(1 - std::pow(b2, t)) / (std::sqrt(v[i]) + eps);
        w[i] -= lr * mhat * r * l;
      } else {
        w[i] -= lr * mhat;
      }
    }
  }
};
}  // namespace

TEST_CASE("Adam and RAdam match an independent float64 computation over several steps") {
  for (bool radam : {false, true}) {
    CAPTURE(radam);
    ParamT<double> p("w", Shape{5});
    Rng rng(21);
    std::vector<double> w(5);
    for (int i = 0; i < 5; ++i) w[i] = p.value[i] = rng.normal();
    AdamT<double> opt({&p}, AdamConfig{0.01, 0.9, 0.999, 1e-8, radam});
    RefAdam ref;
    ref.lr = 0.01;
    ref.radam = radam;
    for (int step = 0; step < 10; ++step) {
      std::vector<double> g(5);
      for (int i = 0; i < 5; ++i) g[i] = p.grad[i] = rng.normal() + 0.1 * step;
      opt.step();
      ref.step(w, g);
    }
    for (int i = 0; i < 5; ++i) CHECK(p.value[i] == doctest::Approx(w[i]).epsilon(1e-12));
    CHECK(opt.t == 10);
  }
}

TEST_CASE("SGD, the global-norm clip and the linear schedule follow their formulas") {
  ParamT<double> a("a", Shape{2}), b("b", Shape{1});
  a.grad[0] = 3;
  a.grad[1] = 0;
  b.grad[0] = 4;
  const double norm = clip_grad_norm<double>({&a, &b}, 1.0);
  CHECK(norm == doctest::Approx(5.0));
  CHECK(a.grad[0] == doctest::Approx(0.6).epsilon(1e-6));
  CHECK(b.grad[0] == doctest::Approx(0.8).epsilon(1e-6));
  CHECK(clip_grad_norm<double>({&a, &b}, 10.0) == doctest::Approx(1.0).epsilon(1e-6));
  CHECK(a.grad[0] == doctest::Approx(0.6).epsilon(1e-6));  // under the limit: unchanged
  SgdT<double> sgd({&a}, 0.5);
  a.value[0] = 1;
  sgd.step();
  CHECK(a.value[0] == doctest::Approx(1 - 0.5 * 0.6).epsilon(1e-6));
  LinearSchedule eps{1.0, 0.05, 250000};
  CHECK(eps(0) == 1.0);
  CHECK(eps(125000) == doctest::Approx(0.525));
  CHECK(eps(10'000'000) == 0.05);
}
