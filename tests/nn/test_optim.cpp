#include <cmath>

#include "module_grad.hpp"
#include "nn/optim.hpp"
#include "tensor/gemm.hpp"

using namespace orthorl;
using namespace orthorl::nn;

namespace {
// Reference Adam (PyTorch's docs) and RAdam (optax.radam) in float64, written from the update
// equations.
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
      if (rt >= 5) {
        const double r = std::sqrt((rt - 4) * (rt - 2) * rinf / ((rinf - 4) * (rinf - 2) * rt));
        w[i] -= lr * r * mhat / (std::sqrt(vhat) + eps);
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
    for (int step = 0; step < 12; ++step) {  // RAdam: 5 momentum steps, then 7 rectified
      std::vector<double> g(5);
      for (int i = 0; i < 5; ++i) g[i] = p.grad[i] = rng.normal() + 0.1 * step;
      opt.step();
      ref.step(w, g);
    }
    for (int i = 0; i < 5; ++i) CHECK(p.value[i] == doctest::Approx(w[i]).epsilon(1e-12));
    CHECK(opt.t == 12);
  }
}

TEST_CASE(
    "RAdam follows a hand-computed sequence: momentum steps, then rectified at the threshold") {
  // One weight w_0 = 1, gradient 2 at every step, lr 0.1, b1 0.9, b2 0.8, eps 0.5. A constant
  // gradient makes m_hat = 2 and v_hat = 4 at every step. rho_inf = 2 / 0.2 - 1 = 9 and
  // rho_t = 9 - 2 t 0.8^t / (1 - 0.8^t): 1, 1.889, 2.705, 3.450, 4.126, 4.737, 5.285, ...
  // Threshold 5 (optax's): steps 1 to 6 are momentum steps of lr m_hat = 0.2, so w_6 = -0.2;
  // step 7 has r_7 = sqrt(1.285 3.285 9 / (5 7 5.285)) = 0.453167 and moves
  // lr r_7 m_hat / (sqrt(v_hat) + eps) = 0.1 0.453167 2 / 2.5 = 0.0362534: w_7 = -0.236253.
  // Threshold 4 (the paper's): step 5 is already rectified, r_5 = 0.129277, a move of
  // 0.1 0.129277 0.8 = 0.0103421 from w_4 = 0.2: w_5 = 0.189658.
  auto run = [](double threshold, int steps) {
    ParamT<double> p("w", Shape{1});
    p.value[0] = 1;
    AdamConfig c{0.1, 0.9, 0.8, 0.5, true, threshold};
    AdamT<double> opt({&p}, c);
    for (int s = 0; s < steps; ++s) {
      p.grad[0] = 2;
      opt.step();
    }
    return p.value[0];
  };
  CHECK(run(5, 1) == doctest::Approx(0.8).epsilon(1e-12));
  CHECK(run(5, 6) == doctest::Approx(-0.2).epsilon(1e-12));
  CHECK(run(5, 7) == doctest::Approx(-0.23625335923501176).epsilon(1e-12));
  CHECK(run(5, 8) == doctest::Approx(-0.2799438695340586).epsilon(1e-12));
  CHECK(run(4, 4) == doctest::Approx(0.2).epsilon(1e-12));
  CHECK(run(4, 5) == doctest::Approx(0.1896578554133244).epsilon(1e-12));
  // A momentum step scales with m_hat, not with the first moment m itself: gradients 1 then 3
  // give m_2 = 0.9 0.1 + 0.1 3 = 0.39, m_hat_2 = 0.39 / 0.19, w_2 = 1 - 0.1 - 0.1 0.39 / 0.19.
  ParamT<double> p("w", Shape{1});
  p.value[0] = 1;
  AdamT<double> opt({&p}, AdamConfig{0.1, 0.9, 0.8, 0.5, true});
  p.grad[0] = 1;
  opt.step();
  p.grad[0] = 3;
  opt.step();
  CHECK(p.value[0] == doctest::Approx(1 - 0.1 - 0.1 * 0.39 / 0.19).epsilon(1e-12));
}

TEST_CASE("step_clipped is clip_grad_norm then one whole-array update, to the bit") {
  // The update walks each parameter in strips; every element must see the arithmetic of one
  // Eigen expression per statement over the whole array (the reference below), whatever its
  // offset: sizes past one strip and not a multiple of 8, and one past kStreamSplitElements,
  // whose strips are cut into blocks, at 1 and 2 threads. Clipping on (max 1) and off (max 1e9).
  REQUIRE(stream_blocks(300001) > 1);
  for (int threads : {1, 2})
    for (bool radam : {false, true})
      for (double max_norm : {1.0, 1e9}) {
        CAPTURE(threads);
        CAPTURE(radam);
        CAPTURE(max_norm);
        const GemmThreadsScope scope(threads);
        std::vector<ParamT<float>> ps;
        for (int n : {2500, 7, 1024, 300001}) ps.emplace_back("p", Shape{n});
        std::vector<ParamT<float>*> params;
        for (auto& p : ps) params.push_back(&p);
        std::vector<Tensor> w, m, v;  // the reference's weights and moments
        Rng rng(5);
        for (auto& p : ps) {
          for (int64_t i = 0; i < p.value.numel(); ++i) p.value[i] = float(rng.normal());
          w.push_back(p.value);
          m.emplace_back(p.value.shape());
          v.emplace_back(p.value.shape());
        }
        const AdamConfig c{1e-3, 0.9, 0.999, 1e-5, radam};
        Adam opt(params, c);
        for (int t = 1; t <= 8; ++t) {  // RAdam: momentum steps, then rectified ones
          std::vector<Tensor> g;
          for (auto& p : ps) {
            for (int64_t i = 0; i < p.grad.numel(); ++i) p.grad[i] = float(0.1 * rng.normal());
            g.push_back(p.grad);
          }
          opt.step_clipped(max_norm);
          // Reference: the clip, then Adam's statements each over a whole array.
          std::vector<ParamT<float>> gs;
          for (auto& gi : g) {
            gs.emplace_back("g", gi.shape());
            gs.back().grad = gi;
          }
          std::vector<ParamT<float>*> gp;
          for (auto& x : gs) gp.push_back(&x);
          clip_grad_norm(gp, max_norm);
          const double bc1 = 1 - std::pow(c.beta1, t), bc2 = 1 - std::pow(c.beta2, t);
          const double rho_inf = 2 / (1 - c.beta2) - 1;
          const double rho_t = rho_inf - 2 * t * std::pow(c.beta2, t) / bc2;
          const bool adaptive = !radam || rho_t >= c.radam_threshold;
          const double rect = radam && adaptive ? std::sqrt((rho_t - 4) * (rho_t - 2) * rho_inf /
                                                            ((rho_inf - 4) * (rho_inf - 2) * rho_t))
                                                : 1.0;
          const float b1 = float(c.beta1), b2 = float(c.beta2), eps = float(c.eps);
          const float step = float(c.lr * rect / bc1), sqrt_bc2 = float(std::sqrt(bc2));
          for (size_t i = 0; i < ps.size(); ++i) {
            auto gi = gs[i].grad.array();
            m[i].array() = b1 * m[i].array() + (1.0f - b1) * gi;
            v[i].array() = b2 * v[i].array() + (1.0f - b2) * gi.square();
            if (adaptive)
              w[i].array() -= step * m[i].array() / (v[i].array().sqrt() / sqrt_bc2 + eps);
            else
              w[i].array() -= step * m[i].array();
            CHECK(ps[i].grad.identical(gs[i].grad));  // the clipped gradient, as clip_grad_norm's
            CHECK(ps[i].value.identical(w[i]));
          }
        }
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
