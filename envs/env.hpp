// The environment interface: Gymnasium semantics in C++.
//
// reset(seed) starts an episode and writes the first observation; step(action) advances one
// step and writes the next observation. `terminated` marks a terminal state of the MDP (do not
// bootstrap); `truncated` marks a time limit (bootstrap from the observation). Both can hold on
// the same step. Observations are always written as float32 into a caller-owned buffer of
// observation_space().numel() elements (MinAtar's booleans as 0/1), so that a vector env
// steps without allocating. An action is a view the env checks against its action space: one
// int for a Discrete space, numel floats for a Box.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace orthorl {
class Archive;  // tensor/archive.hpp
class Rng;      // tensor/rng.hpp
}  // namespace orthorl

namespace orthorl::envs {

// One action: a Discrete index, or the numel floats of a Box action (viewed, not copied: the
// floats must outlive the view). An int converts implicitly, so env.step(3, obs) reads as it says.
class ActionView {
 public:
  // Both implicit, so that an int or a span of floats is an action as it stands.
  ActionView(int index) : index_or_size_(index) {}
  ActionView(std::span<const float> values)
      : values_(values.data()), index_or_size_(int(values.size())), box_(1) {}

  bool is_discrete() const { return box_ == 0; }
  int index() const { return index_or_size_; }  // Discrete only
  std::span<const float> values() const {       // Box only
    return {values_, box_ ? size_t(index_or_size_) : 0};
  }
  std::string str() const;  // "3" or "[0.5, -2]"

 private:
  // Sixteen bytes without padding, so that a step passes the view in two registers and making
  // one from an index is a single move (a bool here would leave padding bytes to preserve).
  const float* values_ = nullptr;
  int index_or_size_ = 0;
  int box_ = 0;  // 1 for a Box action
};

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
  // Throws invalid_argument for an extent <= 0, bounds that are not one per element, a NaN
  // bound or low > high.
  static Space box(std::vector<int> shape, std::vector<double> low, std::vector<double> high,
                   std::string dtype = "float32");
  int numel() const;                              // 1 for Discrete
  bool contains(std::span<const float> x) const;  // Box: shape-sized and within bounds
  bool contains(int action) const { return kind == Kind::kDiscrete && action >= 0 && action < n; }
  std::string str() const;  // "Discrete(2)", "Box(4,) float32"
  // "[0, 1]" for Discrete(2); Box: "[-2, 2]" when every element has those bounds, else
  // "low [-1, -1, -8], high [1, 1, 8]"; shortest round-trip numbers.
  std::string bounds_str() const;

  // Why `action` is not an action of this space, or "" when it is: the other kind, an index
  // outside [0, n), a Box action of another size, or an element that is not finite or (when
  // check_bounds) outside its [low, high], naming the element, its value and the bounds.
  std::string refusal(ActionView action, bool check_bounds = true) const;
  bool operator==(const Space&) const = default;
  // A uniformly random action from rng: integer(n), or one uniform(low, high) per element
  // written into box (numel floats; the bounds must be finite).
  ActionView sample(Rng& rng, std::span<float> box) const;
};

// What one step returns besides the observation.
struct StepResult {
  double reward = 0;
  bool terminated = false;
  bool truncated = false;
  // The simulation failed and reset itself (MuJoCo's instability): truncated too, and the
  // observation is the last one of the episode, not a successor; drop the transition.
  bool unstable = false;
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
  // Advance one step. An action the env refuses throws invalid_argument before anything
  // changes; stepping an ended episode throws logic_error.
  virtual StepResult step(ActionView action, std::span<float> obs) = 0;

  // A one-line (classic control) or grid (MinAtar) picture of the current state.
  virtual std::string render() const = 0;

  // The internal state, for tests and `orthorl env trace` (classic control: the float64 state).
  virtual std::vector<double> state() const;
  virtual void set_state(std::span<const double> s);

  // Checkpoints (tensor/archive.hpp): every field that determines the env's future (its id and
  // the options its trajectory depends on, state, step count, random stream), named. The same
  // function writes and reads; writing leaves the env unchanged, and reading checks every field
  // and changes nothing unless all pass (a corrupt or foreign checkpoint throws RunError).
  // The default throws that the env does not support checkpoints.
  virtual void archive(Archive& ar);
  // archive() as the bytes of an archive of its own, and back: restore(snapshot()) continues the
  // same trajectory bit for bit; bytes the env refuses leave it as it was.
  std::string snapshot() const;
  void restore(std::string_view bytes);
};

using EnvPtr = std::unique_ptr<Env>;

// A checkpoint field that must equal this env's value (its id, an option): written as it is; on
// reading, a stored value that differs throws RunError naming both.
void archive_constant(Archive& ar, std::string_view name, const std::string& value);
void archive_constant(Archive& ar, std::string_view name, double value);
void archive_constant(Archive& ar, std::string_view name, int value);
void archive_constant(Archive& ar, std::string_view name, bool value);
void archive_constant(Archive& ar, std::string_view name, const char* value) = delete;

}  // namespace orthorl::envs
