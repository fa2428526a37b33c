#include "nn/optim.hpp"

#include <algorithm>
#include <cmath>

#include "tensor/archive.hpp"
#include "tensor/gemm.hpp"

namespace orthorl::nn {

template <typename T>
double grad_norm(const std::vector<ParamT<T>*>& params) {
  // Eight running sums, element i of a parameter into sum i mod 8, then the sums in order: a
  // fixed order that does not wait for each addition before the next (one sum would).
  constexpr int kLanes = 8;
  double lanes[kLanes] = {};
  for (ParamT<T>* p : params) {
    if (!p->trainable) continue;
    const T* g = p->grad.data();
    const int64_t n = p->grad.numel(), whole = n - n % kLanes;
    for (int64_t i = 0; i < whole; i += kLanes)
      for (int j = 0; j < kLanes; ++j) lanes[j] += double(g[i + j]) * double(g[i + j]);
    for (int64_t i = whole; i < n; ++i) lanes[i - whole] += double(g[i]) * double(g[i]);
  }
  double sq = 0;
  for (const double lane : lanes) sq += lane;
  return std::sqrt(sq);
}

double clip_scale(double norm, double max_norm) {
  ORTHORL_CHECK(max_norm > 0,
                "clip_grad_norm: max_norm must be > 0, got " + std::to_string(max_norm));
  return std::min(1.0, max_norm / (norm + 1e-6));
}

template <typename T>
double clip_grad_norm(const std::vector<ParamT<T>*>& params, double max_norm) {
  const double norm = grad_norm(params);
  const double scale = clip_scale(norm, max_norm);
  if (scale < 1.0)
    for (ParamT<T>* p : params)
      if (p->trainable) p->grad.array() *= T(scale);
  return norm;
}

template <typename T>
void SgdT<T>::step() {
  for (ParamT<T>* p : params)
    if (p->trainable) p->value.array() -= T(lr) * p->grad.array();
}

template <typename T>
AdamT<T>::AdamT(std::vector<ParamT<T>*> p, AdamConfig c) : cfg(c) {
  for (ParamT<T>* q : p)
    if (q->trainable) {
      params.push_back(q);
      m.emplace_back(q->value.shape());
      v.emplace_back(q->value.shape());
    }
}

template <typename T>
void AdamT<T>::step(double grad_scale) {
  ++t;
  const double bc1 = 1.0 - std::pow(cfg.beta1, double(t));
  const double bc2 = 1.0 - std::pow(cfg.beta2, double(t));
  const T b1 = T(cfg.beta1), b2 = T(cfg.beta2), eps = T(cfg.eps);
  // RAdam's rectification term for this step (rho_t >= threshold: adaptive; else momentum).
  double rect = 0;
  bool adaptive = true;
  if (cfg.radam) {
    const double rho_inf = 2.0 / (1.0 - cfg.beta2) - 1.0;
    const double rho_t = rho_inf - 2.0 * double(t) * std::pow(cfg.beta2, double(t)) / bc2;
    adaptive = rho_t >= cfg.radam_threshold;
    if (adaptive)
      rect =
          std::sqrt((rho_t - 4) * (rho_t - 2) * rho_inf / ((rho_inf - 4) * (rho_inf - 2) * rho_t));
  }
  const T scale = T(grad_scale);
  const T sqrt_bc2 = T(std::sqrt(bc2));
  const T step_size = T(cfg.lr * (cfg.radam && adaptive ? rect : 1.0) / bc1);
  // Strips of kStrip elements, each taken through every statement while it is in L1: one pass
  // over the parameter-sized arrays instead of one per statement. Every statement is
  // element-wise and a strip starts at a multiple of 8 elements of 64-byte aligned storage, so
  // each element goes through the same vector or scalar arithmetic as in one whole-array pass.
  // A large parameter's strips are cut into blocks that run on up to gemm_threads() threads.
  constexpr int64_t kStrip = 1024;
  for (size_t i = 0; i < params.size(); ++i) {
    const int64_t n = params[i]->grad.numel(), strips = (n + kStrip - 1) / kStrip;
    const int blocks = std::max(1, int(std::min<int64_t>(strips, stream_blocks(n))));
    const int64_t span = (strips + blocks - 1) / blocks * kStrip;  // elements a block
    for_each_block(blocks, [&](int b) {
      for (int64_t s = b * span; s < std::min(n, (b + 1) * span); s += kStrip) {
        const int64_t len = std::min(kStrip, n - s);
        auto g = params[i]->grad.array().segment(s, len);
        auto w = params[i]->value.array().segment(s, len);
        auto mi = m[i].array().segment(s, len);
        auto vi = v[i].array().segment(s, len);
        if (grad_scale != 1.0) g *= scale;  // the global-norm clip, in place as clip_grad_norm's
        // Moments.
        mi = b1 * mi + (T(1) - b1) * g;
        vi = b2 * vi + (T(1) - b2) * g.square();
        if (adaptive)
          // Adam: theta -= (lr / bc1) m / (sqrt(v) / sqrt(bc2) + eps);
          // RAdam: theta -= lr r_t m_hat / (sqrt(v_hat) + eps), the same with lr r_t.
          w -= step_size * mi / (vi.sqrt() / sqrt_bc2 + eps);
        else
          // RAdam before rectification: theta -= lr m_hat
          w -= step_size * mi;
      }
    });
  }
}

double LinearSchedule::operator()(int64_t step) const {
  if (duration <= 0 || step >= duration) return end;
  const double frac = std::min(1.0, double(step) / double(duration));
  return start + (end - start) * frac;
}

template <typename T>
void AdamT<T>::archive(Archive& ar) {
  ar("t", t);
  for (size_t i = 0; i < params.size(); ++i) {
    ar("m" + std::to_string(i), m[i]);  // trainable parameter i's first moment
    ar("v" + std::to_string(i), v[i]);
  }
}

template double grad_norm<float>(const std::vector<ParamT<float>*>&);
template double grad_norm<double>(const std::vector<ParamT<double>*>&);
template double clip_grad_norm<float>(const std::vector<ParamT<float>*>&, double);
template double clip_grad_norm<double>(const std::vector<ParamT<double>*>&, double);
template struct SgdT<float>;
template struct SgdT<double>;
template struct AdamT<float>;
template struct AdamT<double>;

}  // namespace orthorl::nn
