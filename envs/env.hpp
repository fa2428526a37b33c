// The environment interface: Gymnasium semantics in C++.
//
// reset(seed) starts an episode and writes the first observation; step(action) advances one
// step and writes the next observation. `terminated` marks a terminal state of the MDP (do not
// bootstrap); `truncated` marks a time limit (bootstrap from the observation). Both can hold on
// the same step. Observations are always written as float32 into a caller-owned buffer of
// observation_space().numel() elements (MinAtar's booleans as 0/1), so that a vector env
// steps without allocating.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace orthorl::envs {

// An observation or action space: Discrete(n), or a Box with shape, bounds and dtype.
struct Space {
  enum class Kind { kDiscrete, kBox };
  Kind kind = Kind::kDiscrete;
  int n = 0;                 // Discrete: number of actions
  std::vector<int> shape;    // Box: extents
  std::vector<double> low;   // Box: per-element lower bound (numel entries)
  std::vector<double> high;  // Box: per-element upper bound
  std::string dtype;         // "int64" for Discrete; "float32", "bool" for Box

  static Space discrete(int n);
  static Space box(std::vector<int> shape, std::vector<double> low, std::vector<double> high,
                   std::string dtype = "float32");
  int numel() const;                           // 1 for Discrete
  bool contains(std::span<const float> x) const;  // Box: shape-sized and within bounds
  bool contains(int action) const { return kind == Kind::kDiscrete && action >= 0 && action < n; }
  std::string str() const;                     // "Discrete(2)", "Box(4,) float32"
};

// What one step returns besides the observation.
struct StepResult {
  double reward = 0;
  bool terminated = false;
  bool truncated = false;
  bool done() const { return terminated || truncated; }
};

class Env {
 public:
  virtual ~Env() = default;

  virtual std::string id() const = 0;
  virtual const Space& observation_space() const = 0;
  virtual const Space& action_space() const = 0;

  // Start an episode; a seed re-seeds the env's own random stream, no seed continues it.
  virtual void reset(std::optional<uint64_t> seed, std::span<float> obs) = 0;
  // Advance one step with a discrete action. Stepping an ended episode throws.
  virtual StepResult step(int action, std::span<float> obs) = 0;

  // A one-line (classic control) or grid (MinAtar) picture of the current state.
  virtual std::string render() const = 0;

  // The internal state, for tests and `orthorl env trace` (classic control: the float64 state).
  virtual std::vector<double> state() const;
  virtual void set_state(std::span<const double> s);

  // Everything that determines the env's future (state, step count, random stream), as bytes,
  // for checkpoints: restore(snapshot()) continues the same trajectory bit for bit.
  virtual std::string snapshot() const;
  virtual void restore(std::string_view bytes);
};

using EnvPtr = std::unique_ptr<Env>;

}  // namespace orthorl::envs
