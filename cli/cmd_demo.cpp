// orthorl demo: the README's main job. A Classic Control sweep on this machine (CartPole-v1,
// DQN, k in {none, 1, 2, 4}, 3 seeds, the full 500k-step budget) on a local process pool,
// then the report table and plots. Rerunning skips finished runs.
#include <unistd.h>

#include <climits>
#include <cstdio>

#include "cli/commands.hpp"
#include "rl/experiments/report.hpp"
#include "rl/experiments/sweep.hpp"

namespace orthorl::cli {

void add_demo_command(CLI::App& app) {
  auto out = std::make_shared<std::string>("runs/demo");
  auto jobs = std::make_shared<int>(2);
  auto seeds = std::make_shared<int>(3);
  auto quiet = std::make_shared<bool>(false);
  CLI::App* sub = app.add_subcommand(
      "demo", "CartPole-v1 DQN sweep over k in {none,1,2,4} with its report (a few minutes)");
  sub->add_option("--out", *out, "Sweep directory")->capture_default_str();
  sub->add_option("--jobs", *jobs, "Runs at once")->capture_default_str();
  sub->add_option("--seeds", *seeds, "Seeds per k")->capture_default_str();
  sub->add_flag("--quiet", *quiet, "No progress on stderr");
  sub->callback([out, jobs, seeds, quiet] {
    rl::SweepSpec spec;
    spec.presets = {"cartpole-dqn"};
    spec.ks = {"none", "1", "2", "4"};
    spec.seeds = *seeds;
    spec.out = *out;
    char exe[PATH_MAX];
    const ssize_t n = ::readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (n <= 0) throw std::runtime_error("demo: cannot locate the orthorl binary");
    std::printf("orthorl demo: %zu CartPole-v1 runs (k = none, 1, 2, 4; %d seeds; 500k steps "
                "each) into %s, %d at a time\n",
                spec.ks.size() * size_t(*seeds), *seeds, out->c_str(), *jobs);
    std::fflush(stdout);
    const rl::SweepReport r =
        rl::run_sweep(spec, *jobs, std::string(exe, n), rl::progress_mode(*quiet));
    std::printf("%d runs: %d already finished, %d finished now, %zu failed\n", r.total, r.skipped,
                r.finished, r.failed.size());
    if (!r.failed.empty() || r.interrupted) throw CLI::RuntimeError(1);
    report_sweep(*out, 50000, true);
    // Why its k_min may not be the README's.
    const std::string note = rl::few_seeds_note(*seeds);
    if (!note.empty()) std::printf("\n%s\n", note.c_str());
  });
}

}  // namespace orthorl::cli
