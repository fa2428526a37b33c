// `orthorl env`: list, trace, stats, play and check the registered environments.
// The work lives in envs/ (registry, trace, random_policy, checker); this file parses and prints.
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "envs/checker.hpp"
#include "envs/minatar/minatar_env.hpp"
#include "envs/mujoco/mujoco_env.hpp"
#include "envs/random_policy.hpp"
#include "envs/registry.hpp"
#include "envs/trace.hpp"
#include "rl/core/evaluator.hpp"
#include "rl/experiments/presets.hpp"
#include "tensor/error.hpp"

namespace orthorl::cli {

namespace {
constexpr const char* kOptionHelp =
    "env option key=value, repeatable; MinAtar takes sticky_action_prob=P, actions=minimal|full, "
    "difficulty_ramping=on|off, max_episode_steps=N; MuJoCo tasks take action_repeat=N, "
    "max_episode_steps=N; classic control takes none";

// What every env subcommand takes: the id and its options.
struct EnvArgs {
  std::string id;
  std::vector<std::string> options;
  envs::EnvPtr make() const { return envs::make(id, envs::EnvOptions::parse(options)); }
};

void add_env_args(CLI::App* sub, EnvArgs& a) {
  sub->add_option("--env", a.id, "environment id (see `orthorl env list`)")->required();
  sub->add_option("--option,-o", a.options, kOptionHelp);
}

// A space as shape and dtype, with a Box's bounds (one interval when all elements share it).
std::string describe(const envs::Space& space) {
  if (space.kind == envs::Space::Kind::kDiscrete) return space.str();
  return space.str() + " " + space.bounds_str();
}

// env list: two lines per id, its observation and its action space.
void run_list() {
  for (const std::string& id : envs::registered_ids()) {
    const envs::EnvPtr env = envs::make(id);
    std::printf("%-24s observation %s\n%-24s action      %s\n", id.c_str(),
                describe(env->observation_space()).c_str(), "",
                describe(env->action_space()).c_str());
  }
}

// env trace: one JSON object per step.
struct TraceArgs {
  EnvArgs env;
  std::vector<double> state;
  std::vector<double> qpos, qvel;
  std::vector<double> actions;
  uint64_t seed = 0;
};

// The state set after the reset row: --state, or a MuJoCo task's --qpos and --qvel (its
// set_state then zeroes the solver's warm start, as Gymnasium's set_state does).
std::vector<double> initial_state(const TraceArgs& a, const envs::Env& env) {
  if (a.qpos.empty() && a.qvel.empty()) return a.state;
  const auto* m = dynamic_cast<const envs::MujocoEnv*>(&env);
  if (!m)
    throw InputError("env trace: --qpos and --qvel are for MuJoCo tasks; " + a.env.id +
                     " takes --state");
  if (!a.state.empty())
    throw InputError("env trace: --state and --qpos/--qvel given together; give one of them");
  const size_t nq = size_t(m->model().nq), nv = size_t(m->model().nv);
  if (a.qpos.size() != nq || a.qvel.size() != nv)
    throw InputError("env trace: " + a.env.id + " takes --qpos of " + std::to_string(nq) +
                     " values and --qvel of " + std::to_string(nv) + "; got " +
                     std::to_string(a.qpos.size()) + " and " + std::to_string(a.qvel.size()));
  std::vector<double> state = a.qpos;
  state.insert(state.end(), a.qvel.begin(), a.qvel.end());
  return state;
}

void run_trace(const TraceArgs& a) {
  // The actions as indices or as the floats of Box actions, as the env's action space takes them.
  const envs::EnvPtr env = a.env.make();
  const std::vector<double> state = initial_state(a, *env);
  std::vector<envs::TraceStep> steps;
  if (env->action_space().kind == envs::Space::Kind::kDiscrete) {
    std::vector<int> indices;
    for (double v : a.actions) {
      if (!(v == std::floor(v) && std::abs(v) < 1e9)) {
        char text[32];
        std::snprintf(text, sizeof text, "%g", v);
        throw InputError("env trace: --actions " + std::string(text) + " is not an index; " +
                         a.env.id + " has " + env->action_space().str() + " actions");
      }
      indices.push_back(int(v));
    }
    steps = envs::trace(*env, state, indices, a.seed);
  } else {
    const std::vector<float> floats(a.actions.begin(), a.actions.end());
    steps = envs::trace(*env, state, floats, a.seed);
  }
  for (const envs::TraceStep& s : steps) std::printf("%s\n", envs::to_json(s).c_str());
}

// env stats: random-policy episode statistics as one JSON object.
struct StatsArgs {
  EnvArgs env;
  std::string policy = "random";
  std::string actions;
  int episodes = 100;
  uint64_t seed = 0;
};

void run_stats(StatsArgs a) {
  if (a.policy != "random")
    throw InputError("env stats: unknown policy '" + a.policy + "'; accepted: random");
  if (!a.actions.empty()) a.env.options.push_back("actions=" + a.actions);
  const envs::EnvPtr env = a.env.make();
  const envs::EpisodeStats s = envs::random_policy_stats(*env, a.episodes, a.seed);
  const nlohmann::ordered_json j = {
      {"env", a.env.id},
      {"policy", a.policy},
      {"options", a.env.options},
      {"seed", a.seed},
      {"episodes", s.episodes},
      {"mean_return", s.mean_return},
      {"std_return", s.std_return},
      {"sem_return", s.sem_return},
      {"mean_length", s.mean_length},
      {"std_length", s.std_length},
      {"sem_length", s.sem_length},
      {"truncated_episodes", s.truncated_episodes},
  };
  std::printf("%s\n", j.dump().c_str());
}

// env check: the checker's results, exit status 1 if any fails; a skipped check says why.
struct CheckArgs {
  EnvArgs env;
  uint64_t seed = 123;
};

void run_check(const CheckArgs& c) {
  const EnvArgs& a = c.env;
  const envs::EnvPtr env = a.make();
  envs::CheckOptions opt;
  opt.seed = c.seed;
  const std::vector<envs::CheckResult> results = envs::check_env(*env, opt);
  int failed = 0, skipped = 0;
  for (const envs::CheckResult& r : results) {
    const char* status = !r.ok ? "FAIL" : r.skipped ? "skip" : "ok";
    std::printf("%-5s %s: %s\n", status, r.name.c_str(), r.detail.c_str());
    failed += !r.ok;
    skipped += r.skipped;
  }
  const size_t ran = results.size() - size_t(skipped);
  if (failed > 0)
    throw std::runtime_error(a.id + ": " + std::to_string(failed) + " of " + std::to_string(ran) +
                             " checks failed");
  if (skipped > 0) {
    std::printf("%s: all %zu checks that apply passed; %d skipped (see above)\n", a.id.c_str(), ran,
                skipped);
  } else {
    std::printf("%s: all %zu checks passed\n", a.id.c_str(), ran);
  }
}

// The terminal in raw mode (no echo, no line buffering) for as long as this lives.
class RawTerminal {
 public:
  RawTerminal() {
    if (!isatty(STDIN_FILENO) || tcgetattr(STDIN_FILENO, &saved_) != 0)
      throw std::runtime_error("env play needs an interactive terminal on stdin");
    termios raw = saved_;
    raw.c_lflag &= ~tcflag_t(ICANON | ECHO | ISIG);
    raw.c_cc[VMIN] = 1;
    raw.c_cc[VTIME] = 0;
    tcsetattr(STDIN_FILENO, TCSAFLUSH, &raw);
    std::printf("\x1b[?25l");  // hide the cursor
  }
  ~RawTerminal() {
    tcsetattr(STDIN_FILENO, TCSAFLUSH, &saved_);
    std::printf("\x1b[0m\x1b[?25h\n");  // reset colours, show the cursor
    std::fflush(stdout);
  }
  RawTerminal(const RawTerminal&) = delete;
  RawTerminal& operator=(const RawTerminal&) = delete;

 private:
  termios saved_{};
};

enum class Key { kNone, kLeft, kUp, kRight, kDown, kFire, kQuit, kOther };

// The last key pressed within timeout_ms (-1 waits for one); arrows arrive as ESC [ A..D.
Key read_key(int timeout_ms) {
  pollfd p{STDIN_FILENO, POLLIN, 0};
  Key key = Key::kNone;
  while (poll(&p, 1, timeout_ms) > 0) {
    char buf[64];
    const ssize_t n = read(STDIN_FILENO, buf, sizeof buf);
    if (n <= 0) return Key::kQuit;
    for (ssize_t i = 0; i < n; ++i) {
      const char c = buf[i];
      if (c == 'q' || c == 'Q' || c == 3) return Key::kQuit;  // 3 = Ctrl-C in raw mode
      if (c == ' ') {
        key = Key::kFire;
      } else if (c == '\x1b' && i + 2 < n && buf[i + 1] == '[') {
        const char arrow = buf[i + 2];
        key = arrow == 'A'   ? Key::kUp
              : arrow == 'B' ? Key::kDown
              : arrow == 'C' ? Key::kRight
              : arrow == 'D' ? Key::kLeft
                             : Key::kOther;
        i += 2;
      } else {
        key = Key::kOther;
      }
    }
    timeout_ms = 0;  // drain what is already there, then act
  }
  return key;
}

// The agent action for a key: the full-set action if the game's action set has it, else no-op.
int agent_action(const envs::MinAtarEnv& env, Key key) {
  using E = envs::MinAtarEnv;
  const int full = key == Key::kLeft    ? E::kLeft
                   : key == Key::kUp    ? E::kUp
                   : key == Key::kRight ? E::kRight
                   : key == Key::kDown  ? E::kDown
                   : key == Key::kFire  ? E::kFire
                                        : E::kNoop;
  const std::vector<int>& map = env.action_map();
  for (size_t i = 0; i < map.size(); ++i)
    if (map[i] == full) return int(i);
  for (size_t i = 0; i < map.size(); ++i)
    if (map[i] == E::kNoop) return int(i);
  return 0;
}

// env play: a person plays a MinAtar game, one step per frame; or, with --run, the trained
// policy of a run directory plays one episode of the run's env.
struct PlayArgs {
  EnvArgs env;
  std::string run;
  uint64_t seed = 0;
  int frame_ms = 150;
};

// The policy's episode: classic control prints one line per step; MinAtar draws a frame per
// step, animated in place on a terminal and one after another otherwise.
void run_policy_play(const PlayArgs& p) {
  if (!p.env.id.empty() || !p.env.options.empty())
    throw InputError("env play: --run plays the run's own env; drop --env and --option");
  rl::SavedAgent saved = rl::restore_run(p.run);
  const envs::EnvPtr env = rl::env_factory(saved.spec.run)();
  const bool game = dynamic_cast<const envs::MinAtarEnv*>(env.get()) != nullptr;
  const bool animate = game && isatty(STDOUT_FILENO);
  const bool discrete = env->action_space().kind == envs::Space::Kind::kDiscrete;
  const int o = int(env->observation_space().numel());
  std::vector<float> obs(o);
  Tensor batch(Shape{1, o});
  rl::PolicyStep step;
  env->reset(p.seed, obs);
  const std::string title = env->id() + " played by " + p.run;
  double ret = 0;
  for (int t = 1;; ++t) {
    // The policy's action on this observation, then the step.
    std::copy(obs.begin(), obs.end(), batch.data());
    saved.agent->evaluation_policy(batch, step);
    std::string action;
    envs::StepResult r;
    if (discrete) {
      action = std::to_string(step.actions[0]);
      r = env->step(step.actions[0], obs);
    } else {
      const std::span<const float> box(step.box.data(), env->action_space().numel());
      for (float v : box) action += (action.empty() ? "" : ",") + std::to_string(v);
      r = env->step(box, obs);
    }
    ret += r.reward;
    if (!game) {
      std::printf("t=%d action=%s reward=%g return=%g %s\n", t, action.c_str(), r.reward, ret,
                  env->render().c_str());
    } else {
      std::printf("%s%s  t=%d  action=%s  return=%g\n%s", animate ? "\x1b[H\x1b[2J" : "",
                  title.c_str(), t, action.c_str(), ret, env->render().c_str());
      std::fflush(stdout);
      if (animate) ::usleep(useconds_t(p.frame_ms) * 1000);
    }
    if (r.done()) {
      std::printf("episode over (%s) after %d steps, return %g\n",
                  r.terminated ? "terminated" : "truncated", t, ret);
      return;
    }
  }
}

void run_play(const PlayArgs& p) {
  const EnvArgs& a = p.env;
  if (p.frame_ms < 10 || p.frame_ms > 5000)
    throw InputError("env play: --frame-ms must be in [10, 5000], got " +
                     std::to_string(p.frame_ms));
  if (!p.run.empty()) return run_policy_play(p);
  if (a.id.empty())
    throw InputError(
        "env play: give --env ID to play a MinAtar game yourself, or --run RUN to "
        "watch a trained policy");
  const envs::EnvPtr env = a.make();
  const auto* game = dynamic_cast<const envs::MinAtarEnv*>(env.get());
  if (!game) throw InputError("env play: " + a.id + " is not a MinAtar game");
  std::vector<float> obs(env->observation_space().numel());
  RawTerminal terminal;
  env->reset(p.seed, obs);
  double ret = 0;
  int t = 0;
  for (;;) {
    // Draw, read the key of this frame, step.
    std::printf("\x1b[H\x1b[2J%s  t=%d  return=%g\narrows move, space fires, q quits\n%s",
                a.id.c_str(), t, ret, env->render().c_str());
    std::fflush(stdout);
    const Key key = read_key(p.frame_ms);
    if (key == Key::kQuit) return;
    const envs::StepResult r = env->step(agent_action(*game, key), obs);
    ret += r.reward;
    ++t;
    if (r.done()) {
      std::printf(
          "\x1b[H\x1b[2J%s  episode over (%s) after %d steps, return %g\n%s"
          "any key plays again, q quits\n",
          a.id.c_str(), r.terminated ? "terminated" : "truncated", t, ret, env->render().c_str());
      std::fflush(stdout);
      if (read_key(-1) == Key::kQuit) return;
      env->reset(std::nullopt, obs);
      ret = 0;
      t = 0;
    }
  }
}
}  // namespace

void add_env_command(CLI::App& app) {
  CLI::App* env = app.add_subcommand("env", "list, trace, stats, play and check environments");
  env->require_subcommand(1);

  env->add_subcommand("list", "the registered ids with their spaces")->callback(run_list);

  auto trace = std::make_shared<TraceArgs>();
  CLI::App* tr = env->add_subcommand(
      "trace",
      "one JSON line for reset(seed) (t = 0), then one per step; --state applies after it");
  add_env_args(tr, trace->env);
  tr->add_option("--state", trace->state,
                 "internal state v1,v2,... set after the reset row (classic control; a MuJoCo "
                 "task's qpos, qvel and optionally qacc_warmstart)")
      ->delimiter(',');
  tr->add_option("--qpos", trace->qpos, "a MuJoCo task's qpos (nq values) set after the reset row")
      ->delimiter(',');
  tr->add_option("--qvel", trace->qvel, "a MuJoCo task's qvel (nv values), with --qpos")
      ->delimiter(',');
  tr->add_option("--actions", trace->actions,
                 "actions a1,a2,...: indices, or a Box action's floats one action after another")
      ->delimiter(',')
      ->required();
  tr->add_option("--seed", trace->seed, "reset seed")->capture_default_str();
  tr->callback([trace] { run_trace(*trace); });

  auto stats = std::make_shared<StatsArgs>();
  CLI::App* st = env->add_subcommand("stats", "episode return and length of a random policy");
  add_env_args(st, stats->env);
  st->add_option("--policy", stats->policy, "policy: random")->capture_default_str();
  st->add_option("--episodes", stats->episodes, "number of episodes")->capture_default_str();
  st->add_option("--seed", stats->seed, "seed of the env and the policy")->capture_default_str();
  st->add_option("--actions", stats->actions, "MinAtar action set: minimal or full");
  st->callback([stats] { run_stats(*stats); });

  auto play = std::make_shared<PlayArgs>();
  CLI::App* pl = env->add_subcommand(
      "play", "play a MinAtar game (arrows, space, q to quit), or watch a run's policy (--run)");
  pl->add_option("--env", play->env.id, "environment id (see `orthorl env list`)");
  pl->add_option("--option,-o", play->env.options, kOptionHelp);
  pl->add_option("--run", play->run,
                 "run directory: its trained policy plays one episode of the run's env (classic "
                 "control: one line per step; MinAtar: a frame per step)");
  pl->add_option("--seed", play->seed, "reset seed")->capture_default_str();
  pl->add_option("--frame-ms", play->frame_ms, "milliseconds per step")->capture_default_str();
  pl->callback([play] { run_play(*play); });

  auto check = std::make_shared<CheckArgs>();
  CLI::App* ch = env->add_subcommand("check", "run the env checker; exit status 1 on failure");
  add_env_args(ch, check->env);
  ch->add_option("--seed", check->seed, "seed of the checks")->capture_default_str();
  ch->callback([check] { run_check(*check); });
}

}  // namespace orthorl::cli
