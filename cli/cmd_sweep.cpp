// orthorl sweep: the (env x setting x k x seed) grid on a local process pool, or as a Slurm array.
#include <unistd.h>

#include <climits>
#include <cstdio>
#include <sstream>

#include "cli/commands.hpp"
#include "rl/experiments/sweep.hpp"
#include "tensor/atomic_file.hpp"

namespace orthorl::cli {

std::vector<std::string> split_commas(const std::string& list) {
  std::vector<std::string> out;
  std::stringstream ss(list);
  for (std::string item; std::getline(ss, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

namespace {

std::string self_exe() {
  char buf[PATH_MAX];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) throw std::runtime_error("sweep: cannot locate the orthorl binary");
  return std::string(buf, n);
}

struct SweepArgs {
  std::string presets = "cartpole-dqn", ks = "none,1,2,3,4,8", projections = "fixed", inits = "qr";
  rl::SweepSpec spec;
  int jobs = 2;
  std::vector<std::string> grid;
  bool emit_slurm = false, quiet = false;
};

}  // namespace

void add_sweep_command(CLI::App& app) {
  auto a = std::make_shared<SweepArgs>();
  CLI::App* sub = app.add_subcommand("sweep", "Run a bottleneck sweep (env x k x seed)");
  sub->add_option("--preset", a->presets, "Preset, or a comma list (one per env)")
      ->capture_default_str();
  sub->add_option("--k", a->ks, "Comma list of k; 'none' is the baseline")->capture_default_str();
  sub->add_option("--seeds", a->spec.seeds, "Seeds 0..N-1")->capture_default_str();
  sub->add_option("--projection", a->projections,
                  "Mode of the bottlenecked variants, or a comma list (fixed, trainable, gaussian)")
      ->capture_default_str();
  sub->add_option("--init", a->inits,
                  "How a fixed or trainable B is drawn, or a comma list (qr, svd, polar); each but "
                  "qr goes to <variant>+projection_init=<init>")
      ->capture_default_str();
  sub->add_option("--steps", a->spec.steps, "Total env steps per run (default: the preset's)");
  sub->add_option("--set", a->spec.overrides, "Override a preset key in every run");
  sub->add_option("--grid", a->grid,
                  "Sweep a preset key too, key=v1,v2 (repeatable: every combination); runs go "
                  "to <env>/<variant>+<key>=<value>/seed<s>, each setting with its own k_min");
  sub->add_option("--jobs", a->jobs, "Runs at once on this machine")->capture_default_str();
  sub->add_option("--out", a->spec.out, "Sweep directory")->required();
  sub->add_flag("--quiet", a->quiet,
                "No progress on stderr (else a live line on a terminal, a line per run in a file)");
  sub->add_flag("--strict", a->spec.strict,
                "Refuse (exit 2) a grid with a cell that can never learn, instead of warning");
  sub->add_flag("--emit-slurm", a->emit_slurm,
                "Write sweep.sbatch (a Slurm job array) and tasks.txt instead of running");
  sub->callback([a] {
    a->spec.presets = split_commas(a->presets);
    a->spec.ks = split_commas(a->ks);
    a->spec.projections = split_commas(a->projections);
    a->spec.projection_inits = split_commas(a->inits);
    for (const std::string& g : a->grid) a->spec.grid.push_back(rl::parse_grid_axis(g));
    const std::string exe = self_exe();
    if (a->emit_slurm) {
      const std::string script = rl::emit_slurm(a->spec, exe);
      std::printf("wrote %s (submit with: sbatch %s)\n", script.c_str(), script.c_str());
      return;
    }
    const rl::SweepReport r = rl::run_sweep(a->spec, a->jobs, exe, rl::progress_mode(a->quiet));
    std::printf(
        "sweep %s: %d runs, %d already finished, %d finished now, %zu running elsewhere, "
        "%zu failed%s\n",
        a->spec.out.c_str(), r.total, r.skipped, r.finished, r.elsewhere.size(), r.failed.size(),
        r.interrupted ? " (interrupted: rerun the same command to finish)" : "");
    for (const auto& d : r.elsewhere)
      std::printf("  running elsewhere (its lock is held): %s\n", d.c_str());
    for (const auto& f : r.failed) {
      std::printf("  failed: %s; the end of %s/log.txt:\n", f.c_str(), f.c_str());
      std::string log;
      try {
        log = read_file(f + "/log.txt");
      } catch (const std::exception&) {
      }
      // Its last five lines.
      size_t pos = log.size();
      for (int n = 0; n < 6 && pos != std::string::npos && pos > 0; ++n)
        pos = log.rfind('\n', pos - 1);
      std::printf("%s\n", log.empty() ? "    (empty: the process died before writing anything)"
                                      : log.substr(pos == std::string::npos ? 0 : pos + 1).c_str());
    }
    if (!r.failed.empty() || r.interrupted) throw CLI::RuntimeError(1);
  });
}

}  // namespace orthorl::cli
