// Sweeps: the grid (env x setting x variant x seed) of one algorithm's runs, run on a local process
// pool or emitted as a Slurm job array, into one sweep directory (rl/run_layout.hpp).
//
// Runs start in seed-major order (the whole grid at seed 0 first). Each run is a child process
// `orthorl train ...` with OMP_NUM_THREADS=1, its output in <run>/log.txt. A finished run
// (summary.json present) is skipped; an interrupted one (a checkpoint but no summary) is resumed
// with --resume; so a killed sweep, rerun, finishes the rest and loses nothing. A run that another
// process is training (its lock is held: a second sweep on the same directory, or a Slurm task) is
// skipped as running elsewhere. Every cell's config is resolved and validated before the first run
// starts; a cell that can never learn is warned about once (refused with strict). A sweep directory
// made with another grid or config is refused.
#pragma once

#include <string>
#include <vector>

#include "rl/core/progress.hpp"

namespace orthorl::rl {

// One --grid axis: a config key and the values it takes, one setting each.
struct GridAxis {
  std::string key;
  std::vector<std::string> values;
};

// "key=v1,v2,..." -> {key, {v1, v2, ...}}; an InputError names what is malformed.
GridAxis parse_grid_axis(const std::string& text);

struct SweepSpec {
  std::vector<std::string> presets;  // one per env, e.g. {"cartpole-dqn", "acrobot-dqn"}
  std::vector<std::string> ks;       // "none" for the baseline, else integers
  int seeds = 10;                    // seeds 0 .. seeds-1
  std::vector<std::string> projections = {"fixed"};  // the modes of the non-baseline variants
  // How the fixed and trainable variants draw B (qr, svd, polar); each but qr is a setting of
  // its variant ("+projection_init=svd"). The baseline and a Gaussian B draw none: once each.
  std::vector<std::string> projection_inits = {"qr"};
  std::vector<std::string> overrides;  // key=value applied to every run
  std::vector<GridAxis> grid;          // hyperparameters swept besides k: every combination
  int64_t steps = 0;                   // total_timesteps override; 0 keeps the preset's
  std::string out;                     // the sweep directory
  bool strict = false;                 // refuse a cell that can never learn (not in sweep.json)
};

struct SweepRun {
  std::string preset, env, variant, projection, dir;
  std::string setting;  // its --grid values and a non-qr init, "key=value[+key=value...]"
  std::string projection_init = "qr";
  int k = 0;            // 0 for the baseline
  int seed = 0;
  std::vector<std::string> argv;      // the `orthorl train` arguments that produce it
  std::vector<std::string> warnings;  // why its cell can never learn (AgentEntry::warnings)
};

// The grid in a fixed order (env, setting, k, projection mode, seed; the baseline once per env
// and setting), each run with its directory and command.
std::vector<SweepRun> plan_sweep(const SweepSpec& spec);

// Writes (or checks against) <out>/sweep.json; throws std::invalid_argument when the directory
// holds a sweep of another spec.
void claim_sweep_dir(const SweepSpec& spec);

struct SweepReport {
  int total = 0, skipped = 0, finished = 0;
  std::vector<std::string> failed;     // run directories whose process failed
  std::vector<std::string> elsewhere;  // run directories another process is training
  bool interrupted = false;
};

// Runs every unfinished run, `jobs` at a time, with `exe` as the orthorl binary, showing the
// runs done and running on stderr (a live line, or a plain line as each run ends).
SweepReport run_sweep(const SweepSpec& spec, int jobs, const std::string& exe,
                      ProgressMode progress = ProgressMode::kOff);

// A Slurm array script (one task per run, seed-major; every path absolute) and its task list,
// written into the sweep dir; returns the script's path. docs/cluster.md says what a task does.
std::string emit_slurm(const SweepSpec& spec, const std::string& exe);

}  // namespace orthorl::rl
