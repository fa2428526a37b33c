// orthorl eval RUN: the agent a run directory holds, scored by the evaluator training uses, as
// JSON on stdout or in --out FILE.
#include <cstdio>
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
    rl::EvalRequest request;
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
    rl::SavedAgent saved = rl::restore_run(args->run);
    const nlohmann::json result = rl::evaluate_saved(saved, request);
    const std::string text = result.dump(2) + "\n";
    if (args->out.empty()) {
      std::fwrite(text.data(), 1, text.size(), stdout);
    } else {
      atomic_write_file(args->out, text);
    }
  });
}

}  // namespace orthorl::cli
