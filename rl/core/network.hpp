// BottleneckNet: the paper's architecture for every agent, built from the observation space.
//   encoder     z = enc(obs)   an MLP over the flattened observation: Linear(O, D) act
//                              [Linear(D, D) act]... (act after every layer, so z = act(.))
//   projection  h = B^T z      OrthoProjection(D, k); the identity for the baseline (k = D)
//   heads       y_i = head_i(h)  Linear(k, n_i), or with hidden layers Linear(k, W) act ...
// Only h reaches the heads. DQN has one head (Q, n = |A|); an actor-critic has two.
// Shapes: obs (N, O), z (N, D), h (N, k), y_i (N, n_i).
// Random streams: init_rng draws the encoder's, then each head's weights; projection_rng draws B.
#pragma once

#include <string>
#include <vector>

#include "envs/env.hpp"
#include "nn/checkpoint.hpp"
#include "nn/mlp.hpp"
#include "nn/ortho_projection.hpp"
#include "rl/core/config.hpp"

namespace orthorl::rl {

using autograd::Tape;
using autograd::Var;

struct BottleneckNet {
  struct Head {
    std::string name;  // its parameters' prefix ("q", "actor", "critic")
    int outputs = 0;   // n_i
  };

  nn::MLP encoder;
  nn::OrthoProjection projection;
  std::vector<std::string> head_names;
  std::vector<nn::MLP> heads;

  BottleneckNet() = default;
  BottleneckNet(const envs::Space& observation_space, const NetworkConfig& c,
                const std::vector<Head>& heads, Rng& init_rng, Rng& projection_rng);

  struct Features {
    Var z, h;
  };
  Features features(Tape<float>& t, Var obs);                  // encoder, then projection
  Var head(Tape<float>& t, int i, Var h) { return heads[size_t(i)].forward(t, h); }

  // The same network with every parameter frozen (not trainable): a target network.
  BottleneckNet frozen_copy() const;

  // Every parameter by name, as checkpoint fields.
  void archive(Archive& ar) { nn::archive_params<float>(ar, *this); }

  template <typename F>
  void for_each_param(const std::string& prefix, F&& f) {
    encoder.for_each_param(nn::join_name(prefix, "encoder"), f);
    projection.for_each_param(nn::join_name(prefix, "projection"), f);
    for (size_t i = 0; i < heads.size(); ++i)
      heads[i].for_each_param(nn::join_name(prefix, head_names[i]), f);
  }
};

// theta_target <- tau theta_online + (1 - tau) theta_target, parameter by parameter (tau = 1: a
// hard copy). The two lists come from nn::parameters of two networks of one architecture.
void polyak_update(const std::vector<nn::Param*>& target, const std::vector<nn::Param*>& online,
                   double tau);

}  // namespace orthorl::rl
