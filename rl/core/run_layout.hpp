// Where runs live on disk and what their files hold. Shared by the drivers that write runs and
// by `report`, which reads them.
//
// A sweep directory:
//   <sweep>/sweep.json                      the grid and the resolved base config (refuses a rerun
//                                           with a different config)
//   <sweep>/<env>/<variant>/seed<s>/        one run directory per (env, variant, seed), where
//                                           variant = "none" for the baseline, or
//                                           "<projection>-k<k>" (e.g. "fixed-k2", "gaussian-k4"),
//                                           followed, in a sweep with --grid, by its setting:
//                                           "+<key>=<value>" per grid key, in the grid's order
//                                           (e.g. "fixed-k2+lr=1e-4", "none+lr=1e-4")
// A run directory:
//   config.json     the fully resolved config, with build and machine metadata
//   metrics.csv     one row per evaluation, columns named in its header: first the run's
//                   (env_steps, wall_seconds, steps_per_second, eval_return_mean,
//                   eval_return_std), then the agent's (rl/agents/<agent>.hpp), then the
//                   bottleneck diagnostics (effective_rank, normalized_effective_rank, z_norm,
//                   h_norm; rl/core/evaluator.hpp). wall_seconds and steps_per_second are the
//                   only columns that differ between two runs of one config and seed
//   eval_episodes.csv  env_steps,episode,return: every evaluation episode's return
//   summary.json    final figures: {"env", "variant", "projection", "k", "seed", "status":
//                   "finished", "env_steps", "wall_seconds", "final_eval_return",
//                   "final_normalized_effective_rank", ...}; present only once the run finished
//   checkpoint/     state.ckpt (weights, optimizer, RNG, buffer, envs, counters;
//                   tensor/archive.hpp)
//   .lock           held (flock) by the process training the run, so that a second process
//                   refuses the directory and a sweep skips it as running elsewhere
// Every file is written atomically (tensor/atomic_file.hpp).
#pragma once

#include <string>

namespace orthorl::rl {

// The variant directory name: "none", or "<projection>-k<k>"; then "+<setting>" when the run
// is one setting of a sweep's --grid (setting = "<key>=<value>[+<key>=<value>...]").
inline std::string variant_name(const std::string& projection, int k,
                                const std::string& setting = "") {
  const std::string base = projection == "none" ? "none" : projection + "-k" + std::to_string(k);
  return setting.empty() ? base : base + "+" + setting;
}

inline std::string run_dir(const std::string& sweep, const std::string& env,
                           const std::string& variant, int seed) {
  return sweep + "/" + env + "/" + variant + "/seed" + std::to_string(seed);
}

}  // namespace orthorl::rl
