#include "envs/minatar/minatar_env.hpp"

#include <algorithm>
#include <cassert>
#include <cstdint>
#include <stdexcept>
#include <string_view>

#include "envs/minatar/minatar_snapshot.hpp"

namespace orthorl::envs {

namespace {

constexpr std::string_view kSnapshotTag = "MINATAR1";  // the format, version 1

}  // namespace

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

StepResult MinAtarEnv::step(int action, std::span<float> obs) {
  if (!started_) throw std::logic_error(id_ + ": step() before reset()");
  if (ended_) throw std::logic_error(id_ + ": step() after the episode ended; call reset()");
  if (!action_space_.contains(action))
    throw std::invalid_argument(id_ + ": action " + std::to_string(action) + " is outside " +
                                action_space_.str());
  check_obs_buffer(obs);  // before anything moves
  // Sticky actions: one uniform per step, repeat the last executed action below the threshold.
  int a = action_map_[action];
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

std::string MinAtarEnv::snapshot() const {
  if (!started_) throw std::logic_error(id_ + ": snapshot() before reset()");
  return pack();
}

std::string MinAtarEnv::pack() const {
  // The header: format tag, env id, and the options the trajectory depends on.
  std::string out(kSnapshotTag);
  const SnapshotWriter w{out};
  w(uint8_t(id_.size()));
  out += id_;
  w(sticky_);
  w(int(action_map_.size()));
  w(ramping_);
  w(max_steps_);

  // The base: random stream, last executed action, step count, episode flags.
  const Rng::State r = rng_.state();
  for (uint64_t v : r.s) w(v);
  w(r.spare);
  w(r.has_spare);
  w(last_action_);
  w(t_);
  w(started_);
  w(ended_);

  // The game's state.
  game_snapshot(out);
  return out;
}

void MinAtarEnv::restore(std::string_view bytes) {
  const auto refuse = [this](const std::string& what) {
    throw std::invalid_argument(id_ + ": cannot restore the snapshot: " + what);
  };

  // The header: a MinAtar snapshot of this game, of this game's size.
  if (bytes.substr(0, kSnapshotTag.size()) != kSnapshotTag)
    refuse("it is not a MinAtar snapshot (no \"" + std::string(kSnapshotTag) + "\" tag)");
  SnapshotReader in(bytes, id_);
  in.take(kSnapshotTag.size());
  uint8_t id_size = 0;
  in(id_size);
  const std::string_view id = in.take(id_size);
  if (id != id_) refuse("it is a snapshot of " + std::string(id));
  const size_t expected = pack().size();
  if (bytes.size() != expected)
    refuse("it has " + std::to_string(bytes.size()) + " bytes, expected " +
           std::to_string(expected));

  // The options must be this env's, or the trajectory would not continue.
  double sticky = 0;
  int num_actions = 0, max_steps = 0;
  bool ramping = false;
  in(sticky);
  in(num_actions);
  in(ramping);
  in(max_steps);
  if (sticky != sticky_)
    refuse("it was taken with sticky_action_prob " + std::to_string(sticky) + ", this env has " +
           std::to_string(sticky_));
  if (num_actions != int(action_map_.size()))
    refuse("it was taken with " + std::to_string(num_actions) + " actions, this env has " +
           std::to_string(action_map_.size()));
  if (ramping != ramping_)
    refuse("it was taken with difficulty_ramping " + std::string(ramping ? "on" : "off") +
           ", this env has it " + (ramping_ ? "on" : "off"));
  if (max_steps != max_steps_)
    refuse("it was taken with max_episode_steps " + std::to_string(max_steps) + ", this env has " +
           std::to_string(max_steps_));

  // The base fields, each checked.
  Rng::State r{};
  for (uint64_t& v : r.s) in(v);
  in(r.spare);
  in(r.has_spare);
  int last_action = 0, t = 0;
  bool started = false, ended = false;
  in(last_action);
  in(t);
  in(started);
  in(ended);
  if (r.s[0] == 0 && r.s[1] == 0 && r.s[2] == 0 && r.s[3] == 0)
    refuse("its random stream state is all zero");
  if (r.has_spare > 1) refuse("its random stream has_spare = " + std::to_string(r.has_spare));
  if (std::find(action_map_.begin(), action_map_.end(), last_action) == action_map_.end())
    refuse("its last action " + std::to_string(last_action) + " is not in this env's action set");
  if (t < 0) refuse("its step count " + std::to_string(t) + " is negative");
  if (max_steps_ > 0 && t > max_steps_)
    refuse("its step count " + std::to_string(t) + " is past max_episode_steps " +
           std::to_string(max_steps_));
  if (!started) refuse("it is of an env that was never reset");

  // The game's state, checked and assigned last; nothing below throws.
  game_restore(in);
  assert(in.remaining() == 0);
  rng_.set_state(r);
  last_action_ = last_action;
  t_ = t;
  started_ = started;
  ended_ = ended;
}

}  // namespace orthorl::envs
