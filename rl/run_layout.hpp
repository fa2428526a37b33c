// Where runs live on disk and what their files hold. Shared by the drivers that write runs and
// by `report`, which reads them.
//
// A sweep directory:
//   <sweep>/sweep.json                      the grid and the resolved base config (refuses a rerun
//                                           with a different config)
//   <sweep>/<env>/<variant>/seed<s>/        one run directory per (env, variant, seed), where
//                                           variant = "none" for the baseline, or
//                                           "<projection>-k<k>" (e.g. "fixed-k2", "gaussian-k4")
// A run directory:
//   config.json     the fully resolved config, with build and machine metadata
//   metrics.csv     one row per evaluation; columns kMetricsColumns, in that order
//   eval_episodes.csv  env_steps,episode,return: every evaluation episode's return
//   summary.json    final figures: {"env", "variant", "projection", "k", "seed", "status":
//                   "finished", "env_steps", "wall_seconds", "final_eval_return",
//                   "final_normalized_effective_rank", ...}; present only once the run finished
//   checkpoint/     state.ckpt (weights, optimizer, RNG, buffer, counters)
// Every file is written atomically (tensor/atomic_file.hpp).
#pragma once

#include <array>
#include <string>

namespace orthorl::rl {

inline constexpr std::array<const char*, 14> kMetricsColumns = {
    "env_steps",         // environment steps so far (all training envs)
    "wall_seconds",      // since the run started (excluded from determinism comparisons)
    "steps_per_second",  // env steps per wall second since the previous row (likewise)
    "eval_return_mean",  // mean greedy return over the evaluation episodes
    "eval_return_std",   // their standard deviation
    "train_return_mean", // mean return of training episodes finished since the previous row
    "train_episodes",    // how many finished since the previous row
    "td_loss",           // mean TD loss since the previous row
    "q_mean",            // mean Q(s, a) of the sampled batches since the previous row
    "epsilon",           // exploration rate now
    "effective_rank",    // k_eff of the bottleneck features h (delta = 0.01, batch-centred)
    "normalized_effective_rank",  // k_eff / k (k = encoder width for the baseline)
    "z_norm",            // mean ||z|| of encoder features over the evaluation batch
    "h_norm",            // mean ||h|| of bottleneck features
};

// The variant directory name: "none", or "<projection>-k<k>".
inline std::string variant_name(const std::string& projection, int k) {
  return projection == "none" ? "none" : projection + "-k" + std::to_string(k);
}

inline std::string run_dir(const std::string& sweep, const std::string& env,
                           const std::string& variant, int seed) {
  return sweep + "/" + env + "/" + variant + "/seed" + std::to_string(seed);
}

}  // namespace orthorl::rl
