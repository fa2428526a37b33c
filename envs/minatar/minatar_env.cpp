#include "envs/minatar/minatar_env.hpp"

#include <algorithm>
#include <stdexcept>

#include "tensor/archive.hpp"

namespace orthorl::envs {

MinAtarEnv::MinAtarEnv(std::string id, int channels, std::vector<int> minimal_actions,
                       const std::vector<std::string>& channel_names, const MinAtarOptions& opt)
    : ramping_(opt.difficulty_ramping),
      id_(std::move(id)),
      channels_(channels),
      channel_names_(channel_names),
      sticky_(opt.sticky_action_prob),
      max_steps_(opt.max_episode_steps) {
  if (!(opt.sticky_action_prob >= 0 && opt.sticky_action_prob <= 1))
    throw std::invalid_argument(id_ + ": sticky_action_prob must be in [0, 1], got " +
                                std::to_string(opt.sticky_action_prob));
  if (opt.max_episode_steps < 0)
    throw std::invalid_argument(id_ + ": max_episode_steps must be >= 0 (0 = no cap), got " +
                                std::to_string(opt.max_episode_steps));
  if (opt.minimal_action_set) {
    action_map_ = std::move(minimal_actions);
  } else {
    action_map_ = {kNoop, kLeft, kUp, kRight, kDown, kFire};
  }
  const int n = kGrid * kGrid * channels_;
  obs_space_ = Space::box({kGrid, kGrid, channels_}, std::vector<double>(n, 0.0),
                          std::vector<double>(n, 1.0), "bool");
  action_space_ = Space::discrete(int(action_map_.size()));
}

void MinAtarEnv::reset(std::optional<uint64_t> seed, std::span<float> obs) {
  check_obs_buffer(obs);
  if (seed) rng_ = Rng(*seed);
  game_reset();
  t_ = 0;
  started_ = true;
  ended_ = false;
  observe(obs);
}

StepResult MinAtarEnv::step(ActionView action, std::span<float> obs) {
  if (!started_) throw std::logic_error(id_ + ": step() before reset()");
  if (ended_) throw std::logic_error(id_ + ": step() after the episode ended; call reset()");
  if (!action.is_discrete() || !action_space_.contains(action.index()))
    throw std::invalid_argument(id_ + ": " + action_space_.refusal(action));
  check_obs_buffer(obs);  // before anything moves
  // Sticky actions: one uniform per step, repeat the last executed action below the threshold.
  int a = action_map_[action.index()];
  if (rng_.uniform() < sticky_) a = last_action_;
  last_action_ = a;

  StepResult r;
  bool terminal = false;
  r.reward = game_step(a, terminal);
  ++t_;
  r.terminated = terminal;
  r.truncated = max_steps_ > 0 && t_ >= max_steps_;
  ended_ = r.done();
  observe(obs);
  return r;
}

void MinAtarEnv::check_obs_buffer(std::span<float> obs) const {
  if (int(obs.size()) != obs_space_.numel())
    throw std::invalid_argument(id_ + ": observation buffer has " + std::to_string(obs.size()) +
                                " elements, expected " + std::to_string(obs_space_.numel()));
}

void MinAtarEnv::observe(std::span<float> obs) const {
  std::fill(obs.begin(), obs.end(), 0.0f);
  game_observe(obs);
}

std::string MinAtarEnv::render() const {
  // One coloured cell per grid square: the highest set channel picks the colour.
  std::vector<float> obs(obs_space_.numel());
  observe(obs);
  static const int kColours[] = {196, 46, 226, 51, 201, 208, 33, 250, 129, 118};
  std::string out;
  for (int y = 0; y < kGrid; ++y) {
    for (int x = 0; x < kGrid; ++x) {
      int top = -1;
      for (int c = 0; c < channels_; ++c)
        if (obs[cell(y, x, c)] > 0.5f) top = c;
      if (top < 0) {
        out += "\x1b[48;5;236m  ";
      } else {
        out += "\x1b[48;5;" + std::to_string(kColours[top % 10]) + "m  ";
      }
    }
    out += "\x1b[0m\n";
  }
  for (int c = 0; c < channels_; ++c)
    out += "\x1b[48;5;" + std::to_string(kColours[c % 10]) + "m  \x1b[0m " + channel_names_[c] +
           (c + 1 < channels_ ? "  " : "\n");
  return out;
}

void MinAtarEnv::archive(Archive& ar) {
  // The id and the options the trajectory depends on must be this env's.
  archive_constant(ar, "id", id_);
  archive_constant(ar, "sticky_action_prob", sticky_);
  archive_constant(ar, "num_actions", int(action_map_.size()));
  archive_constant(ar, "difficulty_ramping", ramping_);
  archive_constant(ar, "max_episode_steps", max_steps_);

  // The base: random stream, last executed action, step count, episode flags (copies, assigned
  // after every check).
  Rng rng = rng_;
  int last_action = last_action_, t = t_;
  bool started = started_, ended = ended_;
  ar("rng", rng)("last_action", last_action)("t", t)("started", started)("ended", ended);
  if (ar.reading()) {
    const Rng::State r = rng.state();
    if (r.s[0] == 0 && r.s[1] == 0 && r.s[2] == 0 && r.s[3] == 0)
      ar.fail("rng", "the stream state is all zero");
    if (std::find(action_map_.begin(), action_map_.end(), last_action) == action_map_.end())
      ar.fail("last_action",
              "full action " + std::to_string(last_action) + " is not in this env's action set");
    if (t < 0) ar.fail("t", "step count " + std::to_string(t) + " is negative");
    if (max_steps_ > 0 && t > max_steps_)
      ar.fail("t", "step count " + std::to_string(t) + " is past max_episode_steps " +
                       std::to_string(max_steps_));
    if (max_steps_ > 0 && t == max_steps_ && !ended)
      ar.fail("ended", "step " + std::to_string(t) + " is the step cap: the episode has ended");
    if (!started && (t != 0 || ended))
      ar.fail("started", "an env never reset has taken no step and has not ended");
  }

  // The game's state once reset, checked and assigned last; nothing below throws.
  if (started) archive_game(ar);
  if (!ar.reading()) return;
  rng_ = rng;
  last_action_ = last_action;
  t_ = t;
  started_ = started;
  ended_ = ended;
}

}  // namespace orthorl::envs
