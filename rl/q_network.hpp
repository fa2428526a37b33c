// QNetwork: encoder -> OrthoProjection -> Q head, the architecture of the paper's DQN.
// Shapes: obs (N, O), z (N, D), h (N, k) (k = D for the baseline), q (N, A).
//   encoder: Linear(O, D) act [Linear(D, D) act]...   (act after every layer, so z = act(.))
//   projection: h = B^T z per row (OrthoProjection; identity in mode none)
//   head: Linear(k, A), or with hidden layers Linear(k, W) act ... Linear(W, A)
#pragma once

#include "nn/mlp.hpp"
#include "nn/ortho_projection.hpp"
#include "rl/dqn_config.hpp"

namespace orthorl::rl {

using autograd::Tape;
using autograd::Var;

struct QNetwork {
  nn::MLP encoder;
  nn::OrthoProjection projection;
  nn::MLP head;

  // init_rng draws the encoder and head weights; projection_rng draws B.
  QNetwork(int obs_size, int num_actions, const DqnConfig& c, Rng& init_rng, Rng& projection_rng);

  struct Out {
    Var z, h, q;
  };
  Out forward(Tape<float>& t, Var obs);

  // The same network with every parameter frozen (not trainable): a target network.
  QNetwork frozen_copy() const;
  // theta_target <- tau theta + (1 - tau) theta_target (tau = 1: a hard copy).
  void update_from(QNetwork& online, double tau);

  int num_actions() const { return head.out_features(); }

  template <typename F>
  void for_each_param(const std::string& prefix, F&& f) {
    encoder.for_each_param(nn::join_name(prefix, "encoder"), f);
    projection.for_each_param(nn::join_name(prefix, "projection"), f);
    head.for_each_param(nn::join_name(prefix, "head"), f);
  }
};

}  // namespace orthorl::rl
