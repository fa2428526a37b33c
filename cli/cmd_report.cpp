// orthorl report: the table, k_min per env and the plots of a sweep directory.
// The work lives in rl/experiments/report.cpp; this file parses, prints and runs
// tools/plot_report.py.
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "rl/experiments/report.hpp"
#include "tensor/error.hpp"

namespace orthorl::cli {

namespace {

struct ReportArgs {
  std::vector<std::string> sweeps;
  std::string out;
  std::string variants;
  int resamples = rl::kDefaultResamples;
  int curve_resamples = rl::kDefaultCurveResamples;
  bool no_plots = false;
};

// The report of one or more sweeps into out, with every option: the command's callback and
// report_sweep.
void run_report(const std::vector<std::string>& sweeps, const std::string& out,
                const std::vector<std::string>& variants, int resamples, int curve_resamples,
                bool plots) {
  rl::ReportOptions options;
  options.variants = variants;
  options.bootstrap.resamples = resamples;
  options.curve_resamples = curve_resamples;
  const rl::Report report = rl::write_report(sweeps, out, options);
  std::fputs(rl::format_report(report).c_str(), stdout);
  std::printf("wrote %s/report.json, scores_rliable.json, report.md\n", out.c_str());
  std::fflush(stdout);
  if (plots) run_plot_script("report", "plot_report.py", out);
}

}  // namespace

void report_sweep(const std::string& sweep, int resamples, bool plots) {
  run_report({sweep}, sweep, {}, resamples, rl::kDefaultCurveResamples, plots);
}

void add_report_command(CLI::App& app) {
  auto a = std::make_shared<ReportArgs>();
  CLI::App* sub = app.add_subcommand(
      "report", "Table (IQM with 95% stratified-bootstrap CIs), k_min and plots of a sweep");
  sub->add_option("SWEEP_DIR", a->sweeps,
                  "Sweep directory (written by `orthorl sweep`), or several to pool into one "
                  "report (with --out)")
      ->required();
  sub->add_option("--out", a->out,
                  "Where the report goes (default: the sweep directory; needed with several)");
  sub->add_option("--variants", a->variants,
                  "Comma list of the variants to report, as their directories are named (none, "
                  "fixed-k2, trainable-k32, ...; default: all)");
  sub->add_option("--resamples", a->resamples, "Bootstrap resamples per table interval")
      ->capture_default_str();
  sub->add_option("--curve-resamples", a->curve_resamples,
                  "Bootstrap resamples per learning-curve point")
      ->capture_default_str();
  sub->add_flag("--no-plots", a->no_plots, "Skip tools/plot_report.py (PNG plots)");
  sub->callback([a] {
    if (a->out.empty() && a->sweeps.size() > 1)
      throw InputError("report: " + std::to_string(a->sweeps.size()) +
                       " sweep directories pool into one report: give --out DIR for it");
    const std::string out = a->out.empty() ? a->sweeps[0] : a->out;
    run_report(a->sweeps, out, split_commas(a->variants), a->resamples, a->curve_resamples,
               !a->no_plots);
  });
}

}  // namespace orthorl::cli
