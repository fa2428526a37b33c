// Twin trainings for the trainability part of the proposition: the projected network
// (theta, W) behind a bottleneck B, and the direct network (theta, C) with h = phi C + c,
// started from C_0 = A_0 = W_0 B and the same theta_0, both trained by plain gradient descent
// (nn::Sgd) on one MSE regression loss, both through the same autograd and nn modules.
// Legend: N states, D feature width, k bottleneck width, m outputs, P hidden width of the head.
// Row convention as in bottleneck_net.hpp: A = W B (D, k), a = b B; [A; a] is (D + 1, k).
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "nn/mlp.hpp"
#include "theory/bottleneck_net.hpp"

namespace orthorl::theory {

struct TwinConfig {
  int n = 32;        // states N
  int d = 12;        // feature width D
  int k = 4;         // bottleneck width k
  int m = 3;         // outputs m
  int hidden = 16;   // head H = Linear(k, P) -> tanh -> Linear(P, m)
  int steps = 1000;  // gradient steps T
  double lr = 0.05;  // step size eta
  nn::ProjectionMode mode = nn::ProjectionMode::kFixed;  // fixed, trainable or gaussian
  std::optional<Tensor64> basis;  // an explicit B (D, k) in place of a drawn one
  double c0_offset = 0;           // C_0 = A_0 + c0_offset (0 is the proposition's C_0 = A_0)
  bool one_step = false;          // also measure the one-step identity of A at every step
  uint64_t seed = 3;
};

// The direct parameterization h = phi C + c, C (D, k), followed by the same head.
template <typename T>
struct DirectNetT {
  nn::LinearT<T> map;  // C, c
  nn::MLPT<T> head;    // theta

  Var forward(Tape<T>& t, Var phi) { return head.forward(t, map.forward(t, phi)); }
  template <typename F>
  void for_each_param(const std::string& prefix, F&& f) {
    map.for_each_param(nn::join_name(prefix, "map"), f);
    head.for_each_param(nn::join_name(prefix, "head"), f);
  }
};

template <typename T>
using ProjectedNetT = BottleneckNetT<T, nn::MLPT<T>>;

// Both networks at step 0 and the regression data they are trained on.
template <typename T>
struct Twins {
  ProjectedNetT<T> projected;
  DirectNetT<T> direct;
  TensorT<T> phi;  // (N, D)
  TensorT<T> y;    // (N, m) targets
};

template <typename T>
Twins<T> make_twins(const TwinConfig& cfg);

// The MSE loss of a network on (phi, y); with backward, its gradients are zeroed first and then
// accumulated into every trainable parameter.
template <typename T, typename Net>
double regression_loss(Net& net, const TensorT<T>& phi, const TensorT<T>& y, Tape<T>& tape,
                       bool backward);

// What the twin trainings did: entries for t = 0..T, or t = 0..T-1 where marked (t < T).
struct TwinTrace {
  std::vector<double> a_gap;        // max |[A_t; a_t] - [C_t; c_t]|
  std::vector<double> theta_gap;    // max |theta_t (projected) - theta_t (direct)|
  std::vector<double> a_norm;       // ||[A_t; a_t]||_F of the projected network
  std::vector<double> c_norm;       // ||[C_t; c_t]||_F of the direct network
  std::vector<double> h_norm;       // mean over states of ||h(s)||, projected network
  std::vector<double> ortho_error;  // max |B_t^T B_t - I|
  std::vector<double> loss;         // projected network's loss
  std::vector<double> a_step;       // max |[A;a]_{t+1} - [A;a]_t| (t < T)
  std::vector<double> one_step;     // max |[A;a]_{t+1} - ([A;a]_t - eta G_t B_t^T B_t)| (t < T)
  Tensor64 basis;                   // B_0
};

template <typename T>
TwinTrace train_twins(const TwinConfig& cfg);

}  // namespace orthorl::theory
