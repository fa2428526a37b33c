// MujocoEnv: the base of Gymnasium-v4-style MuJoCo tasks (gymnasium/envs/mujoco/mujoco_env.py
// and the *_v4.py tasks, as REFERENCES.md section 5 describes them; MuJoCo 2.2.2).
//
// nq, nv, nu = the model's position, velocity and actuator counts.
//
// - Model and data: one immutable model shared by every copy (shared_model), one mjData each.
// - Actions: Box(nu,) float32 with the model's ctrlrange as bounds. An action of another size or
//   kind, or with an element that is not finite, throws invalid_argument naming the env and the
//   action before anything changes. An action outside the bounds is not refused: ctrl = action
//   as given (MuJoCo clamps a limited actuator's force inside the step and leaves ctrl alone),
//   and the ctrl cost charges the raw action, as Gymnasium v4 does.
// - reset(seed): mj_resetData, then the task's qpos and qvel noise from the env's own Rng (a
//   seed re-seeds it, no seed continues it, an env never seeded starts from Rng(0)), then
//   mj_forward; the first observation comes from that state.
// - step: ctrl = action, mj_step frame_skip times, mj_rnePostConstraint once, no mj_forward
//   after (so the derived quantities xpos, cvel, ... lag the integrated qpos and qvel by one
//   substep, as in Gymnasium). dt = timestep x frame_skip. Truncated on step max_steps.
//   A task that computes its reward before the physics (Reacher-v4, Pusher-v4) does it in
//   before_step, which sees the state and derived quantities the step starts from. The body
//   positions it reads there (MujocoTask::lagged_bodies and lagged_xipos) are the ones the last
//   step left, which lag its qpos: mj_forward cannot give them back, so the state and the archive
//   carry them.
// - Options (mujoco_options.hpp, set before the first reset): action_repeat = N runs that step
//   N times with the same action and reports one step: the rewards summed, the info's reward
//   terms ("reward_*" and Humanoid's "forward_reward") summed and its other entries the last
//   repeat's, the flags and the
//   observation the last repeat's; a repeat that ends the episode ends the step. The time limit
//   (max_episode_steps, default the task's) counts repeats, so steps() does too. N = 1 is the
//   plain step, bit for bit.
// - Instability: MuJoCo 2.2.2 resets the simulation itself on a NaN, an Inf or a value above
//   1e10 in qpos, qvel or qacc, and only counts it in mjData.warning. The counters are compared
//   before and after every step; when one moved (any warning but the visual VGEOMFULL) the step
//   is truncated with `unstable` set, its reward and info are 0 and its observation is the one
//   before the step (the last state that is one of the episode's; with action_repeat, the one
//   before the repeat that failed): the post-reset state is never reported as a successor. A
//   caller drops such a transition and counts it.
// - state() / set_state(): qpos, qvel and qacc_warmstart (nq + 2 nv values; the constraint
//   solver's warm start, without which replaying a stored state differs in the last digits).
//   set_state refuses any other length and any value that is not finite, and calls mj_forward
//   (which writes its own warm start) before it puts the given warm start back. qpos and qvel
//   alone (nq + nv values) are also taken, as Gymnasium's set_state does after a reset: the warm
//   start zeroed, then mj_forward's, which also normalises a free joint's quaternion in qpos in
//   place. A state with the warm start is replayed exactly: its qpos too is put back after
//   mj_forward (the normalisation is not idempotent in the last bit). A task with lagged bodies
//   appends their xpos (3 each), then with lagged_xipos every body's xipos (3 each), put back
//   after mj_forward like the warm start; a state without them (nq + nv or nq + 2 nv values)
//   takes mj_forward's, as Gymnasium's set_state does.
// - archive: id, qpos, qvel, act, qacc_warmstart, time, the Rng, the step count and flags, and
//   lagged_xpos / lagged_xipos for a task with lagged positions; restored as an exact state.
#pragma once

#include <array>
#include <span>
#include <string>
#include <vector>

#include "envs/env.hpp"
#include "envs/mujoco/mujoco_model.hpp"
#include "envs/mujoco/mujoco_options.hpp"
#include "tensor/rng.hpp"

namespace orthorl::envs {

// What a task is made of besides its dynamics.
struct MujocoTask {
  std::string id;          // "HalfCheetah-v4"
  std::string model_file;  // a file in envs/mujoco/assets/, or a path
  int frame_skip = 1;      // mj_step calls per env step
  int max_steps = 1000;    // the time limit (Gymnasium's TimeLimit), unless an option sets it
  int obs_size = 0;        // observation elements
  // Bodies whose xpos the reward reads before the physics (Reacher-v4's fingertip and target).
  std::vector<std::string> lagged_bodies = {};
  // Every body's xipos too (Humanoid-v4's mass centre before the step).
  bool lagged_xipos = false;
};

// One entry of a step's info, by Gymnasium's name ("reward_run", "x_velocity", ...).
struct InfoItem {
  const char* name = "";
  double value = 0;
};

class MujocoEnv : public Env {
 public:
  static constexpr int kMaxInfo = 12;  // Humanoid-v4 has 9

  std::string id() const override { return task_.id; }
  const Space& observation_space() const override { return obs_space_; }
  const Space& action_space() const override { return action_space_; }
  void reset(std::optional<uint64_t> seed, std::span<float> obs) override;
  StepResult step(ActionView action, std::span<float> obs) override;
  std::string render() const override;
  std::vector<double> state() const override;
  void set_state(std::span<const double> s) override;
  void archive(Archive& ar) override;
  // The options (action repeat, time limit); before the first reset only (logic_error after).
  void set_options(const MujocoOptions& options);

  // The last step's info: each reward term and the task's extras (all 0 after an unstable step).
  std::span<const InfoItem> info() const { return {info_.data(), size_t(n_info_)}; }
  double dt() const { return model_->opt.timestep * task_.frame_skip; }  // seconds per step
  int frame_skip() const { return task_.frame_skip; }                    // mj_step calls per step
  int steps() const { return t_; }               // in this episode, each repeat counted
  int max_steps() const { return max_steps_; }   // the time limit, in the same steps
  int action_repeat() const { return repeat_; }  // physics steps per step()
  const mjModel& model() const { return *model_; }
  // The simulation, for tests and tools; writing into it bypasses every check of this class.
  mjData& data() { return *data_; }
  const mjData& data() const { return *data_; }

 protected:
  explicit MujocoEnv(MujocoTask task);

  // The task's reset noise: write data().qpos and data().qvel (they hold qpos0 and 0) from rng.
  virtual void reset_model(Rng& rng) = 0;
  // The observation of the current state (obs_size floats).
  virtual void observe(std::span<float> obs) const = 0;
  // Before the physics of a step (the action checked): for a reward of the state the step
  // starts from. The default does nothing.
  virtual void before_step(std::span<const float> action);
  // After a stable step: the reward, whether the state is terminal, and the info (add()).
  // qpos_before is qpos before the step, action the raw action.
  virtual StepResult evaluate(std::span<const double> qpos_before,
                              std::span<const float> action) = 0;
  // Appends one info entry of this step.
  void add_info(const char* name, double value);

 private:
  void check_obs_size(std::span<float> obs) const;
  void write_obs(std::span<float> obs);
  // The lagged positions: the lagged bodies' xpos, then (lagged_xipos) every body's xipos, 3
  // values each; and putting them back into mjData.
  std::vector<double> lagged_positions() const;
  void put_lagged_positions(std::span<const double> xs);
  size_t lagged_xipos_size() const { return task_.lagged_xipos ? 3 * size_t(model_->nbody) : 0; }
  // One repeat: the task's step on the raw action, its observation into last_obs_.
  StepResult physics_step(std::span<const float> a);

  MujocoTask task_;
  ModelPtr model_;
  DataPtr data_;
  Space obs_space_, action_space_;
  Rng rng_;
  std::vector<double> qpos_before_;  // (nq) the step's starting qpos
  std::vector<int> lagged_;          // the lagged bodies' ids
  std::vector<float> last_obs_;      // (obs_size) the observation last written
  std::array<InfoItem, kMaxInfo> info_{};
  int n_info_ = 0;
  int repeat_ = 1, max_steps_ = 0;  // the options
  int t_ = 0;
  bool started_ = false, ended_ = false;
};

// a^T a in float64, left to right (NumPy's sum of squares below 8 elements). Inline, so that it
// is rounded as the task's own file is compiled (Reacher's without FMA contraction).
inline double sum_of_squares(std::span<const float> a) {
  double s = 0;
  for (const float x : a) s += double(x) * double(x);
  return s;
}

}  // namespace orthorl::envs
