// VectorEnv: N copies of one env, stepped together, in parallel when a step is heavy enough.
//
// N = number of copies, O = observation_space().numel() of one copy, A = action_space().numel().
//
// Seeding: reset(s) resets copy i with the seed Rng(s, Rng::kStreamEnv + i).next(), so every
// copy owns its random stream; later resets of a copy continue its stream (reset without a seed).
// Parallelism: with num_threads T > 1, once the copies of 8 steps in a row took at least
// `parallel_above` each (kParallelAbove unless given: MuJoCo-class envs), steps run them in T
// contiguous blocks, block t = [t N / T, (t + 1) N / T), in an OpenMP parallel region, until one
// step's work (block 0's time times T) falls below it. Lighter steps run inline on the caller:
// the fork and join, and waking a thread that slept through the learner's update, cost more than
// half such a step saves on a 2-vCPU VM, and a spinning thread takes the core the learner or
// another process needs. Eight steps in a row keep one step stretched by preemption on a busy
// machine from starting the team. Each copy writes only its own slots, so which thread steps a
// copy never changes a result: the bytes are the same at any thread count and on either path.
// The thread count is fixed at construction; 0 takes OpenMP's default (OMP_NUM_THREADS).
//
// Autoreset mode: SAME_STEP (Gymnasium's AutoresetMode.SAME_STEP). When copy i ends on a step
// (terminated or truncated), that step reports the ended episode's reward, terminated and
// truncated, and the copy is reset within the same step:
//   obs()        row i is the first observation of the new episode (what to act on next);
//   final_obs()  row i is the observation the step produced before any reset: the ended
//                episode's last observation, for bootstrapping on truncation. For copies that did
//                not end it equals obs() row i, so final_obs() is always s_{t+1} of the
//                transition just taken;
//   episode_return() / episode_length() row i hold the just-finished episode's undiscounted
//                return and step count (valid where done(i)).
// Actions: step(ints) for a Discrete action space, one index per copy; step(floats) for a Box,
// A floats per copy. Bad input is refused before any copy moves: the count, an index outside
// Discrete(n), a float that is not finite. A Box action's bounds are each env's to refuse or to
// clip (Pendulum clips, as Gymnasium does); a copy that throws inside the step has its error
// rethrown after every copy has stepped.
// A step allocates nothing on the heap (the copies' own step() and reset() aside).
#pragma once

#include <chrono>
#include <cstdint>
#include <exception>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "envs/env.hpp"

namespace orthorl::envs {

class VectorEnv {
 public:
  using Factory = std::function<EnvPtr()>;
  static constexpr std::chrono::nanoseconds kParallelAbove = std::chrono::microseconds(100);
  static constexpr int kHeavyStepsToSplit = 8;

  // n copies made by make_env in order, stepped on num_threads threads (0: OpenMP's default)
  // once a step's work reaches parallel_above (0: every step in parallel).
  VectorEnv(int n, const Factory& make_env, int num_threads = 0,
            std::chrono::nanoseconds parallel_above = kParallelAbove);

  int num_envs() const { return int(envs_.size()); }
  int obs_size() const { return obs_size_; }        // O
  int action_size() const { return action_size_; }  // A: 1 for Discrete
  const Space& observation_space() const { return envs_[0]->observation_space(); }
  const Space& action_space() const { return envs_[0]->action_space(); }
  Env& env(int i) { return *envs_.at(i); }

  // Reset every copy (seed rule above) and write obs().
  void reset(uint64_t seed);
  // Step copy i with actions[i] (N indices of a Discrete action space), autoresetting.
  void step(std::span<const int> actions);
  // Step copy i with actions[i A, (i + 1) A) (N x A floats of a Box action space, row-major).
  void step(std::span<const float> actions);

  std::span<const float> obs() const { return obs_; }                  // (N, O)
  std::span<const float> final_obs() const { return final_obs_; }      // (N, O)
  std::span<const double> rewards() const { return rewards_; }         // (N)
  std::span<const uint8_t> terminated() const { return terminated_; }  // (N), 0/1
  std::span<const uint8_t> truncated() const { return truncated_; }    // (N), 0/1
  // (N), 0/1: the last step's StepResult::unstable (truncated too; final_obs() row i is then the
  // observation before the step, not a successor). Not checkpointed: read it after each step.
  std::span<const uint8_t> unstable() const { return unstable_; }
  bool done(int i) const { return terminated_[i] || truncated_[i]; }
  std::span<const double> episode_return() const { return episode_return_; }  // (N)
  std::span<const int> episode_length() const { return episode_length_; }     // (N)

  // Checkpoints (tensor/archive.hpp): the sizes, every copy (Env::archive) and the buffers
  // above. The same function writes and reads; a read that fails part-way (a copy refuses its
  // part) puts every copy and buffer back as it was before throwing.
  void archive(Archive& ar);
  // archive() as the bytes of an archive of its own, and back: restore(snapshot()) continues
  // with the same bytes as if nothing happened.
  std::string snapshot() const;
  void restore(std::string_view bytes);

 private:
  template <typename ActionOf>
  void step_all(ActionOf action_of);  // step() after its checks: copy i with action_of(i)
  void archive_fields(Archive& ar);   // archive() without the roll-back
  template <typename Read>
  void all_or_nothing(const Read& read);  // read(); on a throw, roll back and rethrow
  void step_copy(int i, ActionView action);  // copy i: its observation rows and results
  std::vector<EnvPtr> envs_;
  int obs_size_, action_size_, threads_;
  std::chrono::nanoseconds parallel_above_;
  int heavy_steps_;  // steps in a row whose copies took parallel_above_ or more
  bool started_ = false;
  std::vector<float> obs_, final_obs_;
  std::vector<double> rewards_;
  std::vector<uint8_t> terminated_, truncated_, unstable_;
  std::vector<double> running_return_, episode_return_;  // running: the episode under way
  std::vector<int> running_length_, episode_length_;
  std::vector<std::exception_ptr> errors_;  // a copy's exception, rethrown after the loop
};

}  // namespace orthorl::envs
