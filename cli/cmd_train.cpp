// orthorl train: one run of an agent, from a preset or a config file, with overrides.
#include <algorithm>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "rl/core/signals.hpp"
#include "rl/experiments/presets.hpp"

namespace orthorl::cli {

namespace {

// The keys for --help, from the agents' config structs: every key with its default, what it
// means and where the default comes from; per agent, the defaults of its first preset and what
// its other presets change.
std::string preset_table() {
  std::string s =
      "\nKeys (override with --set key=value, or in a --config file): key = default, what it\n"
      "means, and [where the default comes from: paper = the paper's Appendix A table,\n"
      "purejaxrl = its DQN, which the table follows, cleanrl = ppo_atari.py where the PPO\n"
      "table is silent, purejaxql = its pqn_minatar.py, which the PQN presets follow, ours =\n"
      "our choice where all are silent].\n";
  std::vector<std::string> agents_done;
  for (const rl::Preset& first : rl::presets()) {
    if (std::find(agents_done.begin(), agents_done.end(), first.agent) != agents_done.end())
      continue;
    agents_done.push_back(first.agent);
    s += "\n" + first.agent + ", with the defaults of preset " + first.name + " (" + first.source +
         "):\n";
    for (const rl::KeyDoc& k : rl::find_agent(first.agent).keys()) {
      std::string key = "  " + k.name + " = " + first.config.at(k.name).dump();
      key.resize(std::max<size_t>(key.size() + 1, 38), ' ');
      s += key + k.doc + " [" + rl::to_string(k.source) + "]\n";
    }
    for (const rl::Preset& p : rl::presets()) {
      if (p.agent != first.agent || p.name == first.name) continue;
      std::string diff;
      for (auto it = p.config.begin(); it != p.config.end(); ++it)
        if (first.config.at(it.key()) != it.value())
          diff += (diff.empty() ? "" : ", ") + it.key() + " = " + it.value().dump();
      s += "  preset " + p.name +
           (diff.empty() ? " has the same values (a name for sweeps)" : " differs in: " + diff) +
           "\n";
    }
  }
  return s +
         "\nExit status: 0 finished, 1 the run failed (diverged loss, corrupt checkpoint, I/O),\n"
         "2 bad input (a flag, a config value, a file), 3 stopped by a signal (checkpoint\n"
         "written: rerun with --resume).\n";
}

struct TrainArgs {
  std::string preset, config, projection, init, k, out;
  std::vector<std::string> sets;
  int64_t steps = 0, seed = 0;
  int threads = 0;
  bool resume = false, force = false, strict = false, quiet = false;
};

// The config request of a train invocation: preset or file, then the named options, then --set.
rl::ConfigRequest train_request(const CLI::App& sub, const TrainArgs& a) {
  rl::ConfigRequest r{a.preset, a.config, {}};
  if (!a.projection.empty()) r.overrides.push_back("projection=" + a.projection);
  if (!a.init.empty()) r.overrides.push_back("projection_init=" + a.init);
  if (a.k == "none") {
    if (!a.projection.empty() && a.projection != "none")
      throw InputError("--k none is the baseline, but --projection is " + a.projection +
                       "; accepted: --k none alone, or --projection P --k N");
    r.overrides.push_back("projection=none");
  } else if (!a.k.empty()) {
    if (a.projection == "none")
      throw InputError("--k " + a.k + " with --projection none: the baseline has no bottleneck "
                       "(k is the encoder width); drop --k, or choose a projection");
    r.overrides.push_back("k=" + a.k);
  }
  if (sub.count("--steps")) {
    if (a.steps < 1)
      throw InputError("--steps " + std::to_string(a.steps) + "; accepted: an integer >= 1");
    r.overrides.push_back("total_timesteps=" + std::to_string(a.steps));
  }
  if (sub.count("--threads")) {
    if (a.threads < 1)
      throw InputError("--threads " + std::to_string(a.threads) + "; accepted: an integer >= 1");
    r.overrides.push_back("threads=" + std::to_string(a.threads));
  }
  r.overrides.insert(r.overrides.end(), a.sets.begin(), a.sets.end());
  return r;
}

}  // namespace

void add_train_command(CLI::App& app) {
  auto args = std::make_shared<TrainArgs>();
  CLI::App* sub = app.add_subcommand("train", "Train one agent from a preset or a config file");
  sub->add_option("--preset", args->preset, "Named preset (see below; default cartpole-dqn)");
  sub->add_option("--config", args->config,
                  "A run's config.json (reruns it), or a JSON object of overrides");
  sub->add_option("--projection", args->projection, "none, fixed, trainable or gaussian");
  sub->add_option("--init", args->init, "Orthonormal init of B: qr, svd or polar");
  sub->add_option("--k", args->k, "Bottleneck dimension, or none for the baseline");
  sub->add_option("--seed", args->seed, "Run seed (default 0, or the seed of --config's run)");
  sub->add_option("--steps", args->steps, "Total env steps (overrides total_timesteps)");
  sub->add_option("--threads", args->threads, "Threads that step the vector envs");
  sub->add_option("--set", args->sets, "Override any preset key: --set key=value");
  sub->add_option("--out", args->out, "Run directory")->required();
  sub->add_flag("--resume", args->resume, "Continue from the run directory's checkpoint");
  sub->add_flag("--force", args->force, "Discard a run already in the run directory");
  sub->add_flag("--strict", args->strict,
                "Refuse (exit 2) a config that can never learn, instead of warning");
  sub->add_flag("--quiet", args->quiet,
                "No progress on stderr (else a live line on a terminal, plain lines in a file)");
  sub->footer(preset_table());
  sub->callback([sub, args] {
    if (args->resume && args->force)
      throw InputError("--resume and --force contradict each other; give one");
    const rl::ResolvedConfig c = resolve_config(train_request(*sub, *args));
    if (sub->count("--seed") && args->seed < 0)
      throw InputError("--seed " + std::to_string(args->seed) + "; accepted: an integer >= 0");
    const uint64_t seed = sub->count("--seed") ? uint64_t(args->seed) : c.seed.value_or(0);
    // A run that can never learn: a warning, or bad input under --strict.
    const rl::AgentEntry& agent = rl::find_agent(c.agent);
    const std::vector<std::string> warnings = agent.warnings(c.config);
    if (args->strict && !warnings.empty()) {
      std::string all;
      for (const std::string& w : warnings) all += (all.empty() ? "" : "; ") + w;
      throw InputError("--strict: " + all);
    }
    for (const std::string& w : warnings) std::fprintf(stderr, "orthorl: warning: %s\n", w.c_str());
    rl::install_stop_handlers();
    rl::TrainOptions opt;
    opt.out_dir = args->out;
    opt.resume = args->resume;
    opt.force = args->force;
    opt.progress = rl::progress_mode(args->quiet);
    const rl::TrainResult r = agent.train(c.config, seed, opt);
    if (r.status != "finished") {
      std::fprintf(stderr,
                   "orthorl: stopped by signal %d at env step %lld; checkpoint written to %s; "
                   "rerun with --resume to continue\n",
                   rl::stop_signal(), (long long)r.env_steps, args->out.c_str());
      throw CLI::RuntimeError(kExitStopped);
    }
    const std::string projection = c.config.at("projection").get<std::string>();
    const std::string variant =
        projection == "none" ? "none" : projection + " k=" + c.config.at("k").dump();
    std::printf("%s %s %s seed %llu: final eval return %.2f after %lld steps in %.1f s\n",
                c.config.at("env").get<std::string>().c_str(), c.agent.c_str(), variant.c_str(),
                (unsigned long long)seed, r.final_eval_return, (long long)r.env_steps,
                r.wall_seconds);
  });
}

}  // namespace orthorl::cli
