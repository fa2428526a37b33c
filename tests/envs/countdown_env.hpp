// CountdownEnv: a tiny test-only Env whose episodes are easy to predict, with switchable faults
// so that the checker's tests can see each check fail.
//
// reset draws the episode length L = 1 + integer(max_length) and a tag u = uniform_float() from
// the env's Rng(seed); obs = (steps left, u) inside Box([0, 0], [max_length, 1]); step t (1-based)
// pays reward t; the episode ends on step L, terminated (or truncated, if so constructed).
#pragma once

#include <optional>
#include <stdexcept>
#include <string>

#include "envs/env.hpp"
#include "tensor/rng.hpp"

namespace orthorl::test {

struct CountdownFaults {
  bool ignore_seed = false;         // reset(seed) does not re-seed
  bool obs_out_of_bounds = false;   // the last step's obs is above the space
  bool step_after_end = false;      // a step after the end is accepted
  bool accept_bad_actions = false;  // actions outside Discrete(2) are accepted
};

class CountdownEnv : public envs::Env {
 public:
  explicit CountdownEnv(int max_length = 6, bool truncate = false, CountdownFaults faults = {})
      : max_length_(max_length), truncate_(truncate), faults_(faults) {
    obs_space_ = envs::Space::box({2}, {0, 0}, {double(max_length), 1});
    action_space_ = envs::Space::discrete(2);
  }
  std::string id() const override { return "Countdown"; }
  const envs::Space& observation_space() const override { return obs_space_; }
  const envs::Space& action_space() const override { return action_space_; }

  void reset(std::optional<uint64_t> seed, std::span<float> obs) override {
    if (seed && !faults_.ignore_seed) rng_ = Rng(*seed);
    length_ = 1 + int(rng_.integer(uint64_t(max_length_)));
    tag_ = rng_.uniform_float();
    t_ = 0;
    ended_ = false;
    observe(obs);
  }

  envs::StepResult step(envs::ActionView action, std::span<float> obs) override {
    if (ended_ && !faults_.step_after_end) throw std::logic_error("Countdown: step after the end");
    if (!action_space_.refusal(action).empty() && !faults_.accept_bad_actions)
      throw std::invalid_argument("Countdown: action " + action.str());
    ++t_;
    envs::StepResult r;
    r.reward = t_;
    (truncate_ ? r.truncated : r.terminated) = t_ >= length_;
    ended_ = r.done();
    observe(obs);
    if (ended_ && faults_.obs_out_of_bounds) obs[1] = 2.0f;
    return r;
  }

  std::string render() const override { return "Countdown " + std::to_string(length_ - t_); }

  int length() const { return length_; }
  float tag() const { return tag_; }

 private:
  void observe(std::span<float> obs) const {
    obs[0] = float(length_ - t_);
    obs[1] = tag_;
  }

  int max_length_;
  bool truncate_;
  CountdownFaults faults_;
  envs::Space obs_space_, action_space_;
  Rng rng_;
  int length_ = 0, t_ = 0;
  float tag_ = 0;
  bool ended_ = false;
};

}  // namespace orthorl::test
