// The run: the loop every agent trains under, and everything it owes its run directory
// (rl/core/run_layout.hpp).
//
//   prepare the directory   lock it; refuse one that holds a run unless resuming or forced
//   start or resume         agent.start(seed) and config.json, or the checkpoint read back
//   loop                    agent.iterate() until total_timesteps; every total / num_evals
//                           env steps: evaluate, diagnose, log a metrics row, show progress
//                           (a live line on a terminal, a plain line every tenth of the run
//                           otherwise);
//                           every checkpoint_every_evals evaluations: checkpoint
//   stop                    on SIGTERM, SIGUSR1 or SIGINT (rl/core/signals.hpp): checkpoint and
//                           return "interrupted" (the command exits 3)
//   finish                  checkpoint, summary.json
// A checkpoint is one Archive holding the config and seed it belongs to, the run's counters and
// rows, and the agent (Agent::archive). Resuming from it, even after a SIGKILL, ends with the
// same bytes as a run that never stopped.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "rl/core/agent.hpp"
#include "rl/core/config.hpp"
#include "rl/core/progress.hpp"
#include "rl/core/run_layout.hpp"
#include "rl/core/run_lock.hpp"

namespace orthorl::rl {

struct TrainOptions {
  std::string out_dir;           // run directory; empty: write nothing
  bool resume = false;           // continue from out_dir/checkpoint/state.ckpt
  bool force = false;            // discard a run already in out_dir and start over
  ProgressMode progress = ProgressMode::kOff;  // progress on stderr (rl/core/progress.hpp)
  int64_t stop_at_steps = 0;     // tests: checkpoint and stop as a signal would, at this step
};

struct TrainResult {
  std::string status;            // "finished" or "interrupted"
  int64_t env_steps = 0;
  double final_eval_return = 0;  // mean return of the last evaluation
  double wall_seconds = 0;
  std::vector<std::string> columns;          // metrics.csv's header
  std::vector<std::vector<double>> metrics;  // its rows
};

// What the run records of the agent it trains.
struct RunSpec {
  std::string algorithm;   // "dqn"
  nlohmann::json config;   // the resolved flat config, as config.json records it
  uint64_t seed = 0;
  RunConfig run;
  NetworkConfig network;
  nlohmann::json schedule;  // the agent's schedules in env steps, as followed; config.json's
                            // "schedule" (none if empty)
  nlohmann::json defaults;  // the flat config of a default-constructed experiment: the value of
                            // each key that the checkpoint of an older build does not record
};

class Run {
 public:
  // Prepares the run directory (see above); throws InputError for a directory that is locked,
  // already holds a run (without resume or force), or has no checkpoint to resume.
  Run(RunSpec spec, TrainOptions options);

  TrainResult train(Agent& agent);
  // A run opened with resume: reads its checkpoint into agent without training, and returns the
  // number of evaluations the run had made (what `orthorl eval` scores).
  int64_t restore(Agent& agent);

 private:
  void evaluate_and_log(Agent& agent);
  void save_checkpoint(Agent& agent);
  void load_checkpoint(Agent& agent);
  void archive_counters(Archive& ar);
  void show_progress(double last_return);
  double seconds_since_start() const;
  TrainResult result(const std::string& status, const Agent& agent) const;
  std::string checkpoint_path() const { return opt_.out_dir + "/checkpoint/state.ckpt"; }

  const RunSpec spec_;
  const TrainOptions opt_;
  std::unique_ptr<RunLock> lock_;
  Progress progress_;
  RunWriter writer_;
  Evaluator evaluator_;
  const int64_t eval_interval_;

  // Counters of the run, checkpointed.
  int64_t next_eval_ = 0, evals_done_ = 0, last_row_steps_ = 0, resumed_steps_ = 0;
  double last_eval_return_, last_row_wall_ = 0, wall_offset_ = 0;
  std::chrono::steady_clock::time_point start_;
};

// A trained agent read back from its run directory, for `orthorl eval` and `env play --run`.
struct SavedAgent {
  std::string run_dir;
  RunSpec spec;
  std::unique_ptr<Agent> agent;
  int64_t evals_done = 0;  // the evaluations the run had made when it wrote the checkpoint
};

// The checkpoint of run_dir (the final weights once the run finished, the latest checkpoint of
// an interrupted one) read into agent, which spec's config and seed made. InputError for a
// directory without a checkpoint, locked by a training process, or written by another config.
SavedAgent restore_agent(RunSpec spec, std::unique_ptr<Agent> agent, const std::string& run_dir);

// What `orthorl eval` asks.
struct EvalRequest {
  int episodes = 0;              // evaluation episodes, one per test env; 0: the run's test_envs
  std::optional<uint64_t> seed;  // their reset seed; default: the run's last evaluation's
};

// Scores a saved agent with the Evaluator and diagnostics training uses, as JSON: run,
// algorithm, env, variant, training seed, env_steps, eval_seed, episodes, return mean, std, min
// and max, every return and length, effective_rank, normalized_effective_rank, z_norm, h_norm.
// With the default seed and episodes it repeats the run's last evaluation exactly.
nlohmann::json evaluate_saved(SavedAgent& saved, const EvalRequest& request);

// The summary.json of a finished run.
nlohmann::json run_summary(const RunSpec& spec, const TrainResult& r);

}  // namespace orthorl::rl
