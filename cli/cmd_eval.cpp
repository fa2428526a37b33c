// orthorl eval RUN: the agent a run directory holds, scored by the evaluator training uses, as
// JSON on stdout or in --out FILE.
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "rl/experiments/presets.hpp"
#include "tensor/atomic_file.hpp"

namespace orthorl::cli {

namespace {

struct EvalArgs {
  std::string run, out;
  int episodes = 0;
  int64_t seed = -1;
};

// The agent, config and seed a run directory's config.json records.
rl::ResolvedConfig run_config(const std::string& run) {
  const std::string file = run + "/config.json";
  if (!std::filesystem::is_directory(run) || !std::filesystem::exists(file))
    throw InputError("eval: " + run + " is not a run directory (no " + file + "); expected a "
                     "directory that `orthorl train --out` or a sweep wrote");
  const rl::ResolvedConfig c = rl::resolve_config({"", file, {}});
  if (!c.seed)
    throw InputError("eval: " + file + " is not a run's config.json (it holds no seed); expected "
                     "the one `orthorl train` writes");
  return c;
}

}  // namespace

void add_eval_command(CLI::App& app) {
  auto args = std::make_shared<EvalArgs>();
  CLI::App* sub = app.add_subcommand(
      "eval", "Score the agent of a run directory with the evaluator training uses; JSON out");
  sub->add_option("RUN", args->run, "Run directory (orthorl train --out, or one of a sweep)")
      ->required();
  sub->add_option("--episodes", args->episodes,
                  "Evaluation episodes, one per test env (default: the run's test_envs)");
  sub->add_option("--seed", args->seed,
                  "Reset seed of the episodes (default: the run's last evaluation's, which this "
                  "then repeats exactly)");
  sub->add_option("--out", args->out, "Write the JSON to this file instead of stdout");
  sub->callback([sub, args] {
    const rl::ResolvedConfig c = run_config(args->run);
    rl::EvalRequest request;
    request.run_dir = args->run;
    if (sub->count("--episodes")) {
      if (args->episodes < 1)
        throw InputError("eval: --episodes " + std::to_string(args->episodes) +
                         "; accepted: an integer in [1, 100000]");
      request.episodes = args->episodes;
    }
    if (sub->count("--seed")) {
      if (args->seed < 0)
        throw InputError("eval: --seed " + std::to_string(args->seed) +
                         "; accepted: an integer >= 0");
      request.seed = uint64_t(args->seed);
    }
    const nlohmann::json result = rl::find_agent(c.agent).evaluate(c.config, *c.seed, request);
    const std::string text = result.dump(2) + "\n";
    if (args->out.empty()) {
      std::fwrite(text.data(), 1, text.size(), stdout);
    } else {
      atomic_write_file(args->out, text);
    }
  });
}

}  // namespace orthorl::cli
