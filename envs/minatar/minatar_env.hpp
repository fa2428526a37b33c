// MinAtarEnv: what the five MinAtar games share (kenjyoung/MinAtar v1.0.15,
// minatar/environment.py, as described in REFERENCES.md section 4.1).
//
// - A 10 x 10 grid; observations are (10, 10, C) booleans indexed [row y][column x][channel],
//   row 0 at the top, written as float32 0/1.
// - Full action set ['n','l','u','r','d','f'] = 0..5; the minimal set is a per-game subset, and
//   agent action i of the minimal set means full action minimal[i].
// - Sticky actions: before every game step one uniform is drawn from the env's stream; if it
//   is below sticky_action_prob the previously *executed* action is repeated. The last action
//   starts at 0 and, as in MinAtar, is not cleared by reset().
// - One Rng stream per env, shared by the sticky draw and the game logic, as in MinAtar.
// - An optional step cap truncates an episode (MinAtar itself registers none).
// - archive() names the env id and the options a trajectory depends on, the stream, the last
//   executed action, the step count and flags, then (once reset) the game's state
//   (minatar_archive.hpp); reading checks them all and assigns nothing unless every check passes.
#pragma once

#include <array>

#include "envs/env.hpp"
#include "envs/minatar/minatar_options.hpp"
#include "tensor/rng.hpp"

namespace orthorl::envs {

class MinAtarEnv : public Env {
 public:
  static constexpr int kGrid = 10;
  enum FullAction { kNoop = 0, kLeft = 1, kUp = 2, kRight = 3, kDown = 4, kFire = 5 };

  std::string id() const override { return id_; }
  const Space& observation_space() const override { return obs_space_; }
  const Space& action_space() const override { return action_space_; }
  void reset(std::optional<uint64_t> seed, std::span<float> obs) override;
  StepResult step(ActionView action, std::span<float> obs) override;
  std::string render() const override;
  void archive(Archive& ar) override;

  int channels() const { return channels_; }
  const std::vector<int>& action_map() const { return action_map_; }  // agent -> full action

 protected:
  MinAtarEnv(std::string id, int channels, std::vector<int> minimal_actions,
             const std::vector<std::string>& channel_names, const MinAtarOptions& opt);

  // The game proper. game_reset draws from rng_; game_step takes a full-set action, returns
  // the reward and sets terminal; game_observe writes the (10,10,C) picture into a zeroed obs.
  virtual void game_reset() = 0;
  virtual double game_step(int full_action, bool& terminal) = 0;
  virtual void game_observe(std::span<float> obs) const = 0;
  // The game's part of a checkpoint (archive_game_state): its state written, or read back and
  // assigned through set_game_state, which checks every field first (so the assignment is the
  // last thing that may throw, and all or nothing).
  virtual void archive_game(Archive& ar) = 0;

  // obs index of cell (y, x) on channel c.
  int cell(int y, int x, int c) const { return (y * kGrid + x) * channels_ + c; }

  Rng rng_;
  bool ramping_;

 private:
  void check_obs_buffer(std::span<float> obs) const;
  void observe(std::span<float> obs) const;

  std::string id_;
  int channels_;
  std::vector<int> action_map_;
  std::vector<std::string> channel_names_;
  Space obs_space_, action_space_;
  double sticky_;
  int max_steps_;
  int last_action_ = 0;  // full-set index; survives reset()
  int t_ = 0;
  bool started_ = false, ended_ = false;
};

}  // namespace orthorl::envs
