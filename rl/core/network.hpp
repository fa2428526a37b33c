// BottleneckNet: the paper's architecture for every agent, built from the observation space.
//   encoder     z = enc(obs)   vectors (any space but an image): an MLP over the flattened
//                              observation, Linear(O, D) act [Linear(D, D) act]... (act after every
//                              layer, so z = act(.)); images (rank-3 Box H x W x C, MinAtar's HWC):
//                              permute to CHW, Conv(C -> F, K x K, stride 1, no padding) ReLU,
//                              flatten, then the same MLP from F (H-K+1) (W-K+1) to D; with
//                              encoder_layer_norm (PQN), a LayerNorm over the F channels at each
//                              position between the conv and its ReLU (then flattened position-
//                              major, as Flax's NHWC), and one between each encoder layer and its
//                              activation
//   projection  h = B^T z      OrthoProjection(D, k); the identity for the baseline (k = D)
//   heads       y_i = head_i(h)  Linear(k, n_i), or with hidden layers Linear(k, W) act ...
//               a Gaussian head also holds a state-independent log_std (1, n_i): the policy is
//               N(y_i, diag(e^{2 log_std}))
// Only h reaches the heads. DQN has one head (Q, n = |A|); an actor-critic has two.
// Shapes: obs (N, O) with O = H W C for images, z (N, D), h (N, k), y_i (N, n_i).
// Random streams: init_rng draws the conv's, the encoder's, then each head's weights;
// projection_rng draws B.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "envs/env.hpp"
#include "nn/checkpoint.hpp"
#include "nn/conv2d.hpp"
#include "nn/mlp.hpp"
#include "nn/ortho_projection.hpp"
#include "rl/core/config.hpp"

namespace orthorl::rl {

using autograd::Tape;
using autograd::Var;

struct BottleneckNet {
  // What an agent asks of a head.
  struct HeadSpec {
    std::string name;   // its parameters' prefix ("q", "actor", "critic")
    int outputs = 0;    // n_i
    double gain = 1.0;  // of its weights' init (CleanRL's actor 0.01, critic 1)
    std::optional<double> log_std = std::nullopt;  // a Gaussian head: its log_std's initial value
  };
  struct Head {
    std::string name;
    nn::MLP mlp;
    std::optional<nn::Param> log_std;  // (1, n_i), Gaussian heads only
  };

  std::optional<nn::Conv2d> conv;           // images only
  std::optional<nn::LayerNorm> conv_norm;   // LayerNorm(F) after the conv (encoder_layer_norm)
  int height = 0, width = 0, channels = 0;  // of an image observation
  nn::MLP encoder;
  nn::OrthoProjection projection;
  std::vector<Head> heads;

  BottleneckNet() = default;
  // encoder_gain scales the conv's and the encoder's initial weights (CleanRL's sqrt(2) with
  // orthogonal init). Throws InputError for an image smaller than the kernel.
  BottleneckNet(const envs::Space& observation_space, const NetworkConfig& c,
                const std::vector<HeadSpec>& heads, Rng& init_rng, Rng& projection_rng,
                double encoder_gain = 1.0);
  // The same from a run's seed: its parameter-init and projection streams
  // (Rng::kStreamInit, Rng::kStreamProjection), as every agent builds its network.
  BottleneckNet(const envs::Space& observation_space, const NetworkConfig& c,
                const std::vector<HeadSpec>& heads, uint64_t seed, double encoder_gain = 1.0);

  struct Features {
    Var z, h;
  };
  Features features(Tape<float>& t, Var obs);  // encoder, then projection
  Var head(Tape<float>& t, int i, Var h) { return heads[size_t(i)].mlp.forward(t, h); }

  // The same network with every parameter frozen (not trainable): a target network.
  BottleneckNet frozen_copy() const;

  // Every parameter by name, as checkpoint fields.
  void archive(Archive& ar) { nn::archive_params<float>(ar, *this); }

  template <typename F>
  void for_each_param(const std::string& prefix, F&& f) {
    if (conv) conv->for_each_param(nn::join_name(prefix, "conv"), f);
    if (conv_norm) conv_norm->for_each_param(nn::join_name(prefix, "conv_norm"), f);
    encoder.for_each_param(nn::join_name(prefix, "encoder"), f);
    projection.for_each_param(nn::join_name(prefix, "projection"), f);
    for (Head& head : heads) {
      head.mlp.for_each_param(nn::join_name(prefix, head.name), f);
      if (head.log_std) f(nn::join_name(nn::join_name(prefix, head.name), "log_std"), *head.log_std);
    }
  }
};

// theta_target <- tau theta_online + (1 - tau) theta_target, parameter by parameter (tau = 1: a
// hard copy). The two lists come from nn::parameters of two networks of one architecture.
void polyak_update(const std::vector<nn::Param*>& target, const std::vector<nn::Param*>& online,
                   double tau);

}  // namespace orthorl::rl
