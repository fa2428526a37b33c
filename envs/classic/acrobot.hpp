// Acrobot-v1, following Gymnasium 1.4 gymnasium/envs/classic_control/acrobot.py (Sutton's
// acrobot via rlpy, "book" dynamics) as described in REFERENCES.md section 3.2.
//
// - State (float64): theta1, theta2, dtheta1, dtheta2; theta1 = 0 hangs down, theta2 is relative
//   to link 1. Observation (float32): cos theta1, sin theta1, cos theta2, sin theta2, dtheta1,
//   dtheta2.
// - Actions: Discrete(3), torque -1, 0, +1 on the joint between the links; no torque noise.
// - One classical RK4 step of dt = 0.2 in Gymnasium's operation order, then both angles wrapped
//   into [-pi, pi] and the velocities clamped to +-4 pi and +-9 pi (acrobot.cpp is compiled with
//   -ffp-contract=off so that no FMA changes a bit).
// - Terminated when -cos theta1 - cos(theta1 + theta2) > 1 on the float64 state after the step;
//   reward -1 per step and 0 on the terminating step; truncated on step 500 (a step can be both).
// - reset(seed): each state variable ~ U(-0.1, 0.1) from the env's Rng(seed), rounded to float32
//   as Gymnasium does; reset() without a seed continues the stream; an env never seeded starts
//   from Rng(0).
#pragma once

#include <array>

#include "envs/env.hpp"
#include "tensor/rng.hpp"

namespace orthorl::envs {

class Acrobot : public Env {
 public:
  static constexpr int kMaxEpisodeSteps = 500;  // Gymnasium's TimeLimit for Acrobot-v1

  Acrobot();

  std::string id() const override { return "Acrobot-v1"; }
  const Space& observation_space() const override { return obs_space_; }
  const Space& action_space() const override { return action_space_; }
  void reset(std::optional<uint64_t> seed, std::span<float> obs) override;
  StepResult step(ActionView action, std::span<float> obs) override;
  std::string render() const override;

  // The float64 state (theta1, theta2, dtheta1, dtheta2), taken as given (no wrap, no rounding).
  // set_state() needs a started episode, keeps the step count (so truncation still comes on
  // step 500) and does not revive an ended episode.
  std::vector<double> state() const override;
  void set_state(std::span<const double> s) override;
  void archive(Archive& ar) override;  // classic_checkpoint.hpp

 private:
  void observe(std::span<float> obs) const;

  Rng rng_;
  std::array<double, 4> s_{};  // theta1, theta2, dtheta1, dtheta2
  Space obs_space_, action_space_;
  int t_ = 0;
  bool started_ = false, ended_ = false;
};

}  // namespace orthorl::envs
