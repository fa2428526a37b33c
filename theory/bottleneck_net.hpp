// BottleneckNet: the network of the proposition, s -> H(B^T W phi(s); theta), built from the
// same nn::Linear, nn::OrthoProjection and head modules that training uses.
// Shapes: phi (N, D), W (D, D) as nn::Linear's (in, out) weight, b (D), B (D, k), h (N, k).
// Row convention: z = phi W + b and h = z B, so the composite feature-to-bottleneck map is
// A = W B (D, k) with bias a = b B: the paper's A = B^T W, transposed.
#pragma once

#include <algorithm>
#include <cmath>
#include <string>

#include "nn/linear.hpp"
#include "nn/optim.hpp"
#include "nn/ortho_projection.hpp"
#include "tensor/linalg.hpp"

namespace orthorl::theory {

using autograd::Tape;
using autograd::Var;
using Mat = linalg::Mat<double>;  // also declared, identically, in low_rank_target.hpp
using Vec = linalg::Vec<double>;

// [W; b] of a linear layer, (in + 1, out), in float64.
template <typename T>
linalg::Mat<double> affine_matrix(const nn::LinearT<T>& l) {
  const int in = l.in_features(), out = l.out_features();
  linalg::Mat<double> m(in + 1, out);
  m.topRows(in) = l.weight.value.mat().template cast<double>();
  m.row(in) = l.bias.value.mat().template cast<double>();  // bias (out) is a (1, out) view
  return m;
}

// Sets [W; b] of a linear layer from an (in + 1, out) float64 matrix.
template <typename T>
void set_affine_matrix(nn::LinearT<T>& l, const linalg::Mat<double>& m) {
  const int in = l.in_features(), out = l.out_features();
  l.weight.value.mat() = m.topRows(in).template cast<T>();
  for (int j = 0; j < out; ++j) l.bias.value[j] = T(m(in, j));
}

template <typename T, typename Head>
struct BottleneckNetT {
  nn::LinearT<T> encoder;              // the encoder's last layer: W, b
  nn::OrthoProjectionT<T> projection;  // B
  Head head;                           // theta

  // h = (phi W + b) B
  Var features(Tape<T>& t, Var phi) { return projection.forward(t, encoder.forward(t, phi)); }
  // y = H(h; theta)
  Var forward(Tape<T>& t, Var phi) { return head.forward(t, features(t, phi)); }

  // [A; a] = [W; b] B, (D + 1, k), in float64.
  linalg::Mat<double> composite() const {
    return affine_matrix(encoder) * projection.basis.value.mat().template cast<double>();
  }

  template <typename F>
  void for_each_param(const std::string& prefix, F&& f) {
    encoder.for_each_param(nn::join_name(prefix, "encoder"), f);
    projection.for_each_param(nn::join_name(prefix, "projection"), f);
    head.for_each_param(nn::join_name(prefix, "head"), f);
  }
};

// max |p - q| over the parameters of two modules of the same structure.
template <typename T, typename Module>
double max_param_gap(Module& a, Module& b) {
  const auto pa = nn::parameters<T>(a), pb = nn::parameters<T>(b);
  double gap = 0;
  for (size_t i = 0; i < pa.size(); ++i)
    for (int64_t j = 0; j < pa[i]->value.numel(); ++j)
      gap = std::max(gap, std::abs(double(pa[i]->value[j]) - double(pb[i]->value[j])));
  return gap;
}

}  // namespace orthorl::theory
