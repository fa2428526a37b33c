// orthorl train: one run of an agent from a named preset, with overrides.
#include <unistd.h>

#include <cstdio>
#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "rl/config.hpp"
#include "rl/dqn.hpp"
#include "rl/signals.hpp"

namespace orthorl::cli {

namespace {

// The preset table for --help: every key with its default per preset.
std::string preset_table() {
  std::string s = "\nPresets (the paper's Appendix A, Table \"Classic Control DQN hyperparameters\"):\n";
  for (const auto& name : rl::dqn_preset_names()) {
    s += "  " + name + ":\n";
    const nlohmann::json j = rl::dqn_preset(name);
    for (auto it = j.begin(); it != j.end(); ++it) s += "    " + it.key() + " = " + it.value().dump() + "\n";
  }
  return s + "Any key can be overridden with --set key=value.\n";
}

struct TrainArgs {
  std::string preset = "cartpole-dqn", projection, init, k, out;
  std::vector<std::string> sets;
  int64_t steps = 0;
  uint64_t seed = 0;
  int threads = 0;
  bool resume = false;
};

}  // namespace

// The resolved config of a train invocation: preset, then the named options, then --set.
rl::DqnConfig resolve_dqn_config(const std::string& preset, const std::string& projection,
                                 const std::string& init, const std::string& k, int64_t steps,
                                 int threads, const std::vector<std::string>& sets) {
  nlohmann::json j = rl::dqn_preset(preset);
  if (!projection.empty()) rl::apply_override(j, "projection=" + projection);
  if (!init.empty()) rl::apply_override(j, "projection_init=" + init);
  if (!k.empty()) rl::apply_override(j, "k=" + k);
  if (steps > 0) rl::apply_override(j, "total_timesteps=" + std::to_string(steps));
  if (threads > 0) rl::apply_override(j, "threads=" + std::to_string(threads));
  for (const auto& s : sets) rl::apply_override(j, s);
  rl::DqnConfig c = j.get<rl::DqnConfig>();
  rl::validate(c);
  return c;
}

void add_train_command(CLI::App& app) {
  auto args = std::make_shared<TrainArgs>();
  CLI::App* sub = app.add_subcommand("train", "Train one agent (DQN) from a preset");
  sub->add_option("--preset", args->preset, "Named preset (see below)")->capture_default_str();
  sub->add_option("--projection", args->projection, "none, fixed, trainable or gaussian");
  sub->add_option("--init", args->init, "Orthonormal init of B: qr, svd or polar");
  sub->add_option("--k", args->k, "Bottleneck dimension");
  sub->add_option("--seed", args->seed, "Run seed")->capture_default_str();
  sub->add_option("--steps", args->steps, "Total env steps (overrides total_timesteps)");
  sub->add_option("--threads", args->threads, "threads that step the vector env");
  sub->add_option("--set", args->sets, "Override any preset key: --set key=value");
  sub->add_option("--out", args->out, "Run directory")->required();
  sub->add_flag("--resume", args->resume, "Continue from the run directory's checkpoint");
  sub->footer(preset_table());
  sub->callback([args] {
    const rl::DqnConfig c = resolve_dqn_config(args->preset, args->projection, args->init,
                                               args->k, args->steps, args->threads, args->sets);
    rl::install_stop_handlers();
    rl::TrainOptions opt;
    opt.out_dir = args->out;
    opt.resume = args->resume;
    opt.progress = ::isatty(2);
    const rl::TrainResult r = rl::train_dqn(c, args->seed, opt);
    if (r.status != "finished") {
      std::fprintf(stderr,
                   "orthorl: stopped by signal %d at env step %lld; checkpoint written to %s; "
                   "rerun with --resume to continue\n",
                   rl::stop_signal(), (long long)r.env_steps, args->out.c_str());
      throw CLI::RuntimeError(3);
    }
    std::printf("%s %s seed %llu: final eval return %.2f after %lld steps in %.1f s\n",
                c.env.c_str(), c.projection == "none" ? "none" : (c.projection + " k=" + std::to_string(c.k)).c_str(),
                (unsigned long long)args->seed, r.final_eval_return, (long long)r.env_steps,
                r.wall_seconds);
  });
}

}  // namespace orthorl::cli
