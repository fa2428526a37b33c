// orthorl manifold --run RUN: the value manifold of a run's agent (rl/experiments/manifold.hpp)
// and its plots (tools/plot_manifold.py).
#include <cstdio>
#include <memory>

#include "cli/commands.hpp"
#include "rl/experiments/manifold.hpp"
#include "rl/experiments/presets.hpp"

namespace orthorl::cli {

namespace {

struct ManifoldArgs {
  std::string run, out;
  int episodes = rl::ManifoldRequest{}.episodes;
  int64_t seed = -1;
  bool no_plots = false;
};

}  // namespace

void add_manifold_command(CLI::App& app) {
  auto args = std::make_shared<ManifoldArgs>();
  CLI::App* sub = app.add_subcommand(
      "manifold", "The bottleneck features h of a run's agent along evaluation episodes, by "
                  "value, action and time (the paper's value manifolds): CSV, JSON and plots");
  sub->add_option("--run", args->run, "Run directory (orthorl train --out, or one of a sweep)")
      ->required();
  sub->add_option("--episodes", args->episodes, "Evaluation episodes, one per test env")
      ->capture_default_str();
  sub->add_option("--seed", args->seed,
                  "Reset seed of the episodes (default: the run's last evaluation's)");
  sub->add_option("--out", args->out, "Output directory (default: RUN/manifold)");
  sub->add_flag("--no-plots", args->no_plots, "Skip tools/plot_manifold.py (PNG plots)");
  sub->callback([sub, args] {
    rl::ManifoldRequest request;
    request.episodes = args->episodes;
    if (sub->count("--seed")) {
      if (args->seed < 0)
        throw InputError("manifold: --seed " + std::to_string(args->seed) +
                         "; accepted: an integer >= 0");
      request.seed = uint64_t(args->seed);
    }
    const std::string out = args->out.empty() ? args->run + "/manifold" : args->out;
    rl::SavedAgent saved = rl::restore_run(args->run);
    const nlohmann::json m = rl::write_manifold(saved, request, out);
    double mean_return = 0;
    for (double r : m["returns"]) mean_return += r / double(m["returns"].size());
    std::printf("%s %s %s: %d episodes (mean return %.2f), h of width %d; wrote %s/manifold.csv "
                "and manifold.json\n",
                m["env"].get<std::string>().c_str(), m["algorithm"].get<std::string>().c_str(),
                m["variant"].get<std::string>().c_str(), request.episodes, mean_return,
                m["k"].get<int>(), out.c_str());
    if (!args->no_plots) run_plot_script("manifold", "plot_manifold.py", out);
  });
}

}  // namespace orthorl::cli
