// `orthorl report`: the statistics of a finished (or partly finished) sweep directory.
//
// Reads the layout of rl/run_layout.hpp: <sweep>/<env>/<variant>/seed<s>/. A run counts once its
// summary.json says "status": "finished"; the others are counted as unfinished and left out.
// Per (env, variant) it computes, over the finished seeds:
//   - the final score of each seed: summary.json's final_eval_return;
//   - the table row: IQM over seeds with its stratified-bootstrap percentile interval
//     (rl/statistics.hpp; one task per row, so the strata are trivial);
//   - learning curves: at each metrics.csv row, the IQM and interval of eval_return_mean, of
//     normalized_effective_rank and of the feature norms z_norm and h_norm over seeds (the runs
//     of a variant must share their env_steps column; a point where some seed has no finite
//     value is left out, null in the JSON, as are the norms of runs that predate them).
// Per env (and per --grid setting: "<variant>+<setting>" directories, one row and one k_min
// per setting), k_min over the "fixed-k<k>" variants against that env's "none" baseline
// (rl/statistics.hpp states the rule, with its handling of negative returns).
// Caveats: a cell with too few seeds for its IQM or interval to mean what its name says gets a
// caveat (few_runs_caveat), and a k_min whose cells have fewer seeds than the paper's protocol
// (kProtocolSeeds) is flagged low-confidence, in every output.
//
// Files written into the sweep directory, each atomically:
//   report.json          everything above, for tools/plot_report.py
//   scores_rliable.json  {variant: runs x tasks} for rliable: tasks are the envs in ascending
//                        byte order of their names (listed in report.json "rliable.tasks"), runs
//                        the seeds finished in every env (ascending, "rliable.seeds"); a variant
//                        missing from some env is left out ("rliable.omitted")
//   report.md            the table and k_min as Markdown
// The table's intervals use options.bootstrap (50,000 replicates by default, as rliable); the
// curves the same with curve_resamples replicates. A report is a pure function of the sweep's
// files and the options.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "rl/experiments/statistics.hpp"

namespace orthorl::rl {

// Replicates per curve point: a sweep's curves hold thousands of points (2 envs x 6 variants x
// 2 curves x 100 evaluations), which at 50,000 each would take about a minute; 5,000 keep the
// Monte Carlo error of a band's edge well under its width.
inline constexpr int kDefaultCurveResamples = 5'000;

struct ReportOptions {
  BootstrapOptions bootstrap;  // resamples, confidence and seed of the table's intervals
  int curve_resamples = kDefaultCurveResamples;  // replicates per curve point (same seed)
  // The variant directories to report ("none", "fixed-k2", "trainable-k2+lr=1e-4", ...), in
  // every env; empty reports them all. Each one named must be in some sweep directory.
  std::vector<std::string> variants;
};

// One (env, variant) row of the table.
struct ReportRow {
  std::string env;             // env id: the sweep's first directory level
  std::string variant;         // "none" or "<projection>-k<k>", then "+<setting>" if any
  std::string projection;      // none, fixed, trainable or gaussian
  int k = 0;                   // bottleneck dimension; 0 for the baseline
  std::string setting;         // the sweep's --grid values ("lr=1e-4"), or empty
  std::vector<int> seeds;      // finished seeds, ascending
  std::vector<double> scores;  // their final_eval_return, in the same order
  Interval iqm;                // IQM over seeds with its interval
  std::string caveat;          // what the IQM and interval are not with so few seeds, or empty
                               // (few_runs_caveat)
};

// The recovery threshold of one env (and --grid setting).
struct EnvKMin {
  std::string env;
  std::string setting;               // its --grid setting: each setting has its own baseline
  std::optional<Interval> baseline;  // the "none" row's IQM, if the sweep has one
  std::optional<int> k_min;          // smallest recovering fixed k, if any
  std::string note;                  // why there is no k_min, or empty
  int fewest_seeds = 0;              // fewest seeds of the cells k_min compares
  // Below the paper's protocol (kProtocolSeeds per cell), k_min is low-confidence.
  bool low_confidence() const { return fewest_seeds < kProtocolSeeds; }
  // The cell's name: the env, and "+setting" when the sweep has a grid.
  std::string cell() const;
  // Why k_min is low-confidence, in words; empty when it is not (or no cell was compared).
  std::string confidence_note() const;
};

struct Report {
  std::vector<ReportRow> table;  // by env, then the baseline, then projection and k
  std::vector<EnvKMin> k_min;    // one per env and setting, in table order
  int finished_runs = 0;
  std::vector<std::string> unfinished;  // run directories not (yet) finished
  std::vector<std::string> variants;    // the variants it was limited to (options.variants), or
                                        // empty: all of them
};

// Reads the sweep, computes the report and writes report.json, scores_rliable.json and
// report.md into it. Throws std::invalid_argument naming the path when the directory is missing,
// holds no run directories, has no finished run, or holds malformed or inconsistent run files.
Report write_report(const std::string& sweep_dir, const ReportOptions& options = {});
// The report of several sweep directories as one (their runs pooled per env and variant),
// written into out_dir; a run that two directories both hold is refused, naming both.
Report write_report(const std::vector<std::string>& sweep_dirs, const std::string& out_dir,
                    const ReportOptions& options = {});

// The table and k_min as aligned text, for the terminal.
std::string format_report(const Report& report);
// The same as Markdown.
std::string format_report_markdown(const Report& report);

// Why a sweep of `seeds` seeds per cell can find another k_min than a sweep that follows the
// paper's protocol (the README's headline); empty from kProtocolSeeds seeds on.
std::string few_seeds_note(int seeds);

}  // namespace orthorl::rl
