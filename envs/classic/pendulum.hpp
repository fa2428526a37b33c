// Pendulum-v1, following Gymnasium 1.x gymnasium/envs/classic_control/pendulum.py (the inverted
// pendulum swing-up) as its documentation describes it.
//
// - State (float64): theta (0 upright, counter-clockwise positive, never wrapped) and theta_dot.
//   Observation (float32): cos theta, sin theta, theta_dot.
// - Actions: Box(1,) float32, the torque u in [-2, 2]. A torque outside the bounds is clipped
//   into them, as Gymnasium's step does, not refused: agents with unbounded (Gaussian) policies
//   rely on it. A torque that is not finite, or an action of another size or kind, is refused
//   (invalid_argument) before anything changes. The clipped torque stays float32 where it enters
//   (u^2, 0.001 u^2 and 3 u), as NumPy computes it for a float32 action.
// - One semi-implicit Euler step of dt = 0.05 with g = 10, m = l = 1 in Gymnasium's operation
//   order (pendulum.cpp is compiled with -ffp-contract=off so that no FMA changes a bit):
//     theta_dot' = clip(theta_dot + (3 g / (2 l) sin theta + 3 / (m l^2) u) dt, -8, 8)
//     theta'     = theta + theta_dot' dt
// - Reward -(angle_normalize(theta)^2 + 0.1 theta_dot^2 + 0.001 u^2) on the state before the
//   step, angle_normalize(x) = ((x + pi) mod 2 pi) - pi with NumPy's floored mod. Never
//   terminated; truncated on step 200.
// - reset(seed): theta ~ U(-pi, pi), then theta_dot ~ U(-1, 1), from the env's Rng(seed);
//   reset() without a seed continues the stream; an env never seeded starts from Rng(0).
#pragma once

#include <array>

#include "envs/env.hpp"
#include "tensor/rng.hpp"

namespace orthorl::envs {

class Pendulum : public Env {
 public:
  static constexpr int kMaxEpisodeSteps = 200;  // Gymnasium's TimeLimit for Pendulum-v1

  Pendulum();

  std::string id() const override { return "Pendulum-v1"; }
  const Space& observation_space() const override { return obs_space_; }
  const Space& action_space() const override { return action_space_; }
  void reset(std::optional<uint64_t> seed, std::span<float> obs) override;
  StepResult step(ActionView action, std::span<float> obs) override;
  std::string render() const override;

  // The float64 state (theta, theta_dot), taken as given (no wrap, no clip). set_state() needs a
  // started episode, keeps the step count (so truncation still comes on step 200) and does not
  // revive an ended episode.
  std::vector<double> state() const override;
  void set_state(std::span<const double> s) override;
  void archive(Archive& ar) override;  // classic_checkpoint.hpp

 private:
  void observe(std::span<float> obs) const;

  Rng rng_;
  std::array<double, 2> s_{};  // theta, theta_dot
  Space obs_space_, action_space_;
  int t_ = 0;
  bool started_ = false, ended_ = false;
};

}  // namespace orthorl::envs
