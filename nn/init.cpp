#include "nn/init.hpp"

#include <cmath>

#include "tensor/linalg.hpp"
#include "tensor/error.hpp"

namespace orthorl::nn {

namespace {

struct Fans {
  int in, out;
};

Fans fans_of(const Shape& s) {
  if (s.rank == 2) return {s[0], s[1]};
  if (s.rank == 4) return {s[1] * s[2] * s[3], s[0] * s[2] * s[3]};
  throw std::invalid_argument("init: weight shape " + s.str() +
                              " not accepted; accepted: (in, out) or (O, C, KH, KW)");
}

}  // namespace

Init parse_init(const std::string& name) {
  if (name == "orthogonal") return Init::kOrthogonal;
  if (name == "xavier_uniform") return Init::kXavierUniform;
  if (name == "lecun_normal") return Init::kLecunNormal;
  if (name == "torch_default") return Init::kTorchDefault;
  if (name == "zeros") return Init::kZeros;
  throw InputError("unknown init '" + name +
                              "'; accepted: orthogonal, xavier_uniform, lecun_normal, "
                              "torch_default, zeros");
}

std::string to_string(Init init) {
  switch (init) {
    case Init::kOrthogonal: return "orthogonal";
    case Init::kXavierUniform: return "xavier_uniform";
    case Init::kLecunNormal: return "lecun_normal";
    case Init::kTorchDefault: return "torch_default";
    case Init::kZeros: return "zeros";
  }
  return "?";
}

template <typename T>
void init_weight(TensorT<T>& w, Init init, Rng& rng, double gain) {
  const Fans f = fans_of(w.shape());
  switch (init) {
    case Init::kOrthogonal: {
      // A (rows, cols) view with rows = fan_in for Linear, = O for Conv; QR of the taller side.
      const int rows = w.shape().rank == 2 ? f.in : w.dim(0);
      const int cols = int(w.numel() / rows);
      const int tall = std::max(rows, cols), wide = std::min(rows, cols);
      linalg::Mat<double> g(tall, wide);
      for (int i = 0; i < tall; ++i)
        for (int j = 0; j < wide; ++j) g(i, j) = rng.normal();
      linalg::Mat<double> q = linalg::thin_qr_q<double>(g);
      if (rows < cols) q.transposeInPlace();
      for (int i = 0; i < rows; ++i)
        for (int j = 0; j < cols; ++j) w[int64_t(i) * cols + j] = T(gain * q(i, j));
      break;
    }
    case Init::kXavierUniform: {
      const double a = gain * std::sqrt(6.0 / (f.in + f.out));
      for (int64_t i = 0; i < w.numel(); ++i) w[i] = T(rng.uniform(-a, a));
      break;
    }
    case Init::kLecunNormal: {
      // Truncated normal on [-2, 2] rescaled to variance 1 / fan_in (its stddev is 0.8796).
      const double sd = std::sqrt(1.0 / f.in) / 0.87962566103423978;
      for (int64_t i = 0; i < w.numel(); ++i) {
        double z;
        do z = rng.normal();
        while (std::abs(z) > 2.0);
        w[i] = T(gain * sd * z);
      }
      break;
    }
    case Init::kTorchDefault: {
      const double a = 1.0 / std::sqrt(double(f.in));
      for (int64_t i = 0; i < w.numel(); ++i) w[i] = T(rng.uniform(-a, a));
      break;
    }
    case Init::kZeros:
      w.zero();
      break;
  }
}

template <typename T>
void init_bias(TensorT<T>& b, Init init, int fan_in, Rng& rng) {
  if (init != Init::kTorchDefault) {
    b.zero();
    return;
  }
  const double a = 1.0 / std::sqrt(double(fan_in));
  for (int64_t i = 0; i < b.numel(); ++i) b[i] = T(rng.uniform(-a, a));
}

template void init_weight<float>(TensorT<float>&, Init, Rng&, double);
template void init_weight<double>(TensorT<double>&, Init, Rng&, double);
template void init_bias<float>(TensorT<float>&, Init, int, Rng&);
template void init_bias<double>(TensorT<double>&, Init, int, Rng&);

}  // namespace orthorl::nn
