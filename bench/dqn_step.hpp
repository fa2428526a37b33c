// One DQN-shaped update step, written with the nn/ modules as an agent writes it. Shared by
// bench/bench_dqn_step.cpp (its time) and tests/nn/test_allocation.cpp (its heap allocations).
// N = batch (128), O = observation width (4), H = hidden width (128), k = bottleneck,
// A = actions (2).
//
//   Q(s)  = head(B^T relu(W2 relu(W1 s + b1) + b2))          (mode none: B = I, k = H)
//   y     = r + gamma (1 - terminated) max_a' Q_target(s')_a'  (a constant of the loss)
//   loss  = mean huber(Q(s)_a - y), delta 1                   (smooth L1, as in PyTorch)
//   then one Adam step on the online network; the target network has no trainable parameter.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "autograd/ops.hpp"
#include "nn/linear.hpp"
#include "nn/mlp.hpp"
#include "nn/optim.hpp"
#include "nn/ortho_projection.hpp"
#include "tensor/rng.hpp"

namespace orthorl::bench {

using autograd::Tape;
using autograd::Var;

constexpr int kDqnBatch = 128;   // N
constexpr int kDqnObs = 4;       // O
constexpr int kDqnHidden = 128;  // H
constexpr int kDqnActions = 2;   // A

// GEMM FLOPs of one update step (a multiply-add counts as two):
//   forward  = 2N (O H + H H + [H k] + k A)        ([H k] only when B exists; none: k = H)
//   backward = 2N (O H + 2 H H + [H k] + 2 k A)    (dW1 only, the observations need no grad;
//                                                   dW2 and dX2; dZ only, B is fixed;
//                                                   dW_head and dX_head)
//   step     = 2 forward (online and target) + backward
inline double dqn_step_flops(int k, nn::ProjectionMode mode) {
  const double n = kDqnBatch, o = kDqnObs, h = kDqnHidden, a = kDqnActions;
  const double hk = mode == nn::ProjectionMode::kNone ? 0.0 : h * k;
  const double forward = 2 * n * (o * h + h * h + hk + k * a);
  const double backward = 2 * n * (o * h + 2 * h * h + hk + 2 * k * a);
  return 2 * forward + backward;
}

// The Q-network: MLP encoder O -> H -> H (ReLU after both layers), bottleneck, linear head.
struct QNetwork {
  nn::MLP encoder;                 // (N, O) -> (N, H)
  nn::OrthoProjection projection;  // (N, H) -> (N, k)
  nn::Linear head;                 // (N, k) -> (N, A)

  QNetwork(int k, nn::ProjectionMode mode, uint64_t seed) {
    Rng init(seed, Rng::kStreamInit), basis(seed, Rng::kStreamProjection);
    encoder = nn::MLP({kDqnObs, kDqnHidden, kDqnHidden}, nn::Activation::kReLU,
                      nn::Init::kTorchDefault, init, 1.0, true);
    projection = nn::OrthoProjection(kDqnHidden, k, mode, nn::ProjectionInit::kQr, basis);
    head = nn::Linear(projection.out_features(), kDqnActions, nn::Init::kTorchDefault, init);
  }

  Var forward(Tape<float>& t, Var obs) {
    return head.forward(t, projection.forward(t, encoder.forward(t, obs)));
  }

  template <typename F>
  void for_each_param(const std::string& prefix, F&& f) {
    encoder.for_each_param(nn::join_name(prefix, "encoder"), f);
    projection.for_each_param(nn::join_name(prefix, "projection"), f);
    head.for_each_param(nn::join_name(prefix, "head"), f);
  }
};

// A replay minibatch.
struct DqnBatch {
  Tensor obs;                // (N, O)
  Tensor next_obs;           // (N, O)
  std::vector<int> actions;  // (N)
  Tensor rewards;            // (N, 1)
  Tensor terminated;         // (N, 1), 1 where s' is a terminal state of the MDP
};

// A minibatch of CartPole-like magnitudes: observations in [-1, 1], rewards 1, 5% terminal.
inline DqnBatch random_dqn_batch(Rng& rng) {
  DqnBatch b{Tensor(Shape{kDqnBatch, kDqnObs}), Tensor(Shape{kDqnBatch, kDqnObs}),
             std::vector<int>(kDqnBatch), Tensor(Shape{kDqnBatch, 1}, 1.0f),
             Tensor(Shape{kDqnBatch, 1})};
  for (int64_t i = 0; i < b.obs.numel(); ++i) b.obs[i] = float(rng.uniform(-1, 1));
  for (int64_t i = 0; i < b.next_obs.numel(); ++i) b.next_obs[i] = float(rng.uniform(-1, 1));
  for (int i = 0; i < kDqnBatch; ++i) {
    b.actions[i] = int(rng.integer(kDqnActions));
    b.terminated[i] = rng.bernoulli(0.05) ? 1.0f : 0.0f;
  }
  return b;
}

// The online network, its frozen copy, Adam and the tape, reused across steps.
struct DqnStep {
  QNetwork online;
  QNetwork target;
  std::vector<nn::Param*> online_params, target_params;
  nn::Adam adam;
  Tape<float> tape;
  double gamma = 0.99;

  DqnStep(int k, nn::ProjectionMode mode, uint64_t seed, double lr = 2.5e-4)
      : online(k, mode, seed),
        target(online),
        online_params(nn::parameters<float>(online)),
        target_params(nn::parameters<float>(target)),
        adam(online_params, nn::AdamConfig{.lr = lr}) {
    // The target network is read, never trained: its leaves take no gradient.
    for (nn::Param* p : target_params) p->trainable = false;
  }
  // The parameter lists point into this object's own networks.
  DqnStep(const DqnStep&) = delete;
  DqnStep& operator=(const DqnStep&) = delete;

  // One update on a minibatch; returns the TD loss before the step.
  float update(const DqnBatch& b) {
    using namespace autograd;
    tape.clear();
    // TD target from the target network on s': no node of it requires grad.
    Var q_next = target.forward(tape, tape.leaf(b.next_obs));               // (N, A)
    Var best_next = max(tape, q_next, 1);                                   // (N, 1)
    Var alive = add_scalar(tape, neg(tape, tape.leaf(b.terminated)), 1.0);  // 1 - terminated
    Var y = stop_gradient(tape, add(tape, tape.leaf(b.rewards),
                                    mul_scalar(tape, mul(tape, alive, best_next), gamma)));
    // Q(s, a) of the actions taken and the Huber TD loss.
    Var q = online.forward(tape, tape.leaf(b.obs));  // (N, A)
    Var q_taken = gather(tape, q, b.actions);        // (N, 1)
    Var loss = huber(tape, q_taken, y);
    // Gradients into the online parameters, then Adam.
    nn::zero_grad(online_params);
    tape.backward(loss);
    adam.step();
    return tape.value(loss)[0];
  }
};

}  // namespace orthorl::bench
