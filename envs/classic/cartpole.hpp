// CartPole-v1, following Gymnasium 1.4 gymnasium/envs/classic_control/cartpole.py (Barto, Sutton
// and Anderson's cart-pole) as described in REFERENCES.md section 3.1.
//
// - State (float64): x, x_dot, theta, theta_dot. Observation: the state cast to float32.
// - Actions: Discrete(2), 0 pushes left (-10 N), 1 pushes right (+10 N).
// - Explicit Euler, position first with the old velocity, in Gymnasium's operation order
//   (cartpole.cpp is compiled with -ffp-contract=off so that no FMA changes a bit).
// - Terminated when |x| > 2.4 or |theta| > 12 degrees (strict, on the float64 state after the
//   step); reward +1 on every step including the terminating one; truncated on step 500 (a step
//   can be both).
// - reset(seed): each state variable ~ U(-0.05, 0.05) from the env's Rng(seed); reset() without
//   a seed continues the stream; an env never seeded starts from Rng(0).
#pragma once

#include <array>

#include "envs/env.hpp"
#include "tensor/rng.hpp"

namespace orthorl::envs {

class CartPole : public Env {
 public:
  static constexpr int kMaxEpisodeSteps = 500;  // Gymnasium's TimeLimit for CartPole-v1

  CartPole();

  std::string id() const override { return "CartPole-v1"; }
  const Space& observation_space() const override { return obs_space_; }
  const Space& action_space() const override { return action_space_; }
  void reset(std::optional<uint64_t> seed, std::span<float> obs) override;
  StepResult step(ActionView action, std::span<float> obs) override;
  std::string render() const override;

  // The float64 state (x, x_dot, theta, theta_dot). set_state() needs a started episode, keeps
  // the step count (so truncation still comes on step 500) and does not revive an ended episode.
  std::vector<double> state() const override;
  void set_state(std::span<const double> s) override;
  void archive(Archive& ar) override;  // classic_checkpoint.hpp

 private:
  void observe(std::span<float> obs) const;

  Rng rng_;
  std::array<double, 4> s_{};  // x, x_dot, theta, theta_dot
  Space obs_space_, action_space_;
  int t_ = 0;
  bool started_ = false, ended_ = false;
};

}  // namespace orthorl::envs
