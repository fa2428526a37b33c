// Optimizers over a list of parameters, their global-norm gradient clip and a linear schedule.
// Parameters that are not trainable are skipped and cost no state.
#pragma once

#include <vector>

#include "nn/param.hpp"

namespace orthorl {
class Archive;
}

namespace orthorl::nn {

// Collects pointers to every parameter of a module (trainable or not), in visiting order.
template <typename T, typename Module>
std::vector<ParamT<T>*> parameters(Module& m) {
  std::vector<ParamT<T>*> out;
  m.for_each_param("", [&](const std::string&, ParamT<T>& p) { out.push_back(&p); });
  return out;
}

template <typename T>
void zero_grad(const std::vector<ParamT<T>*>& params) {
  for (ParamT<T>* p : params)
    if (p->trainable) p->zero_grad();
}

// ||g||_2 over all trainable gradients, summed in a fixed order.
template <typename T>
double grad_norm(const std::vector<ParamT<T>*>& params);
// The factor of a global-norm clip at max_norm (> 0): min(1, max_norm / (norm + 1e-6)).
double clip_scale(double norm, double max_norm);
// Scales all trainable gradients by clip_scale(grad_norm(params), max_norm) (PyTorch's
// clip_grad_norm_); returns ||g||_2 before clipping.
template <typename T>
double clip_grad_norm(const std::vector<ParamT<T>*>& params, double max_norm);

// SGD: theta <- theta - lr g
template <typename T>
struct SgdT {
  std::vector<ParamT<T>*> params;
  double lr;
  SgdT(std::vector<ParamT<T>*> p, double lr_) : params(std::move(p)), lr(lr_) {}
  void step();
};

// Adam with PyTorch's semantics (eps added after the square root, bias correction):
//   m <- b1 m + (1 - b1) g,  v <- b2 v + (1 - b2) g^2,
//   theta <- theta - (lr / (1 - b1^t)) m / (sqrt(v) / sqrt(1 - b2^t) + eps).
// With radam: rectified Adam (Liu et al. 2020, Algorithm 2), as optax.radam computes it (the
// optimizer purejaxql's PQN runs):
//   m_hat = m / (1 - b1^t),  v_hat = v / (1 - b2^t),
//   rho_inf = 2 / (1 - b2) - 1,  rho_t = rho_inf - 2 t b2^t / (1 - b2^t);
//   if rho_t >= radam_threshold:
//     theta <- theta - lr r_t m_hat / (sqrt(v_hat) + eps),
//     r_t = sqrt((rho_t - 4)(rho_t - 2) rho_inf / ((rho_inf - 4)(rho_inf - 2) rho_t));
//   else (the variance of the adaptive step is not yet tractable): SGD with momentum,
//     theta <- theta - lr m_hat.
// The threshold is optax's 5 (its `threshold`, compared with >=); the paper's Algorithm 2
// rectifies as soon as rho_t > 4, and PyTorch's RAdam once rho_t > 5 with eps added to sqrt(v).
// With b2 = 0.999 the first 5 steps are momentum steps under threshold 5, the first 4 under 4.
struct AdamConfig {
  double lr = 1e-3;
  double beta1 = 0.9;
  double beta2 = 0.999;
  double eps = 1e-8;
  bool radam = false;
  double radam_threshold = 5.0;
};

template <typename T>
struct AdamT {
  std::vector<ParamT<T>*> params;
  AdamConfig cfg;
  int64_t t = 0;                 // steps taken
  std::vector<TensorT<T>> m, v;  // one pair per trainable parameter, in params order

  AdamT(std::vector<ParamT<T>*> p, AdamConfig c);
  // One update. With grad_scale != 1 each gradient is first multiplied by T(grad_scale) in
  // place, in the same pass over memory as the update: step(clip_scale(grad_norm(params), c))
  // is clip_grad_norm(params, c) then step(), to the bit, with one pass over the gradients less.
  void step(double grad_scale = 1.0);
  // clip_grad_norm(params, max_norm) then step(), fused so; max_norm 0 does not clip.
  void step_clipped(double max_norm) {
    step(max_norm > 0 ? clip_scale(grad_norm(params), max_norm) : 1.0);
  }
  void set_lr(double lr) { cfg.lr = lr; }
  // The step count and the moments, as checkpoint fields (tensor/archive.hpp).
  void archive(Archive& ar);
};

using Sgd = SgdT<float>;
using Adam = AdamT<float>;

// value(step) = start + (end - start) min(1, step / duration): epsilon and learning-rate decay.
struct LinearSchedule {
  double start, end;
  int64_t duration;
  double operator()(int64_t step) const;
};

}  // namespace orthorl::nn
