// RunWriter: the files of one run directory (layout in rl/run_layout.hpp), each rewritten
// atomically whole, so that a run killed at any moment leaves only complete files.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace orthorl::rl {

class RunWriter {
 public:
  // An empty dir writes nothing (tests and benchmarks); otherwise the directory is created.
  explicit RunWriter(std::string dir);

  bool enabled() const { return !dir_.empty(); }
  const std::string& dir() const { return dir_; }
  std::string checkpoint_path() const { return dir_ + "/checkpoint/state.ckpt"; }

  void write_config(const nlohmann::json& config) const;
  // One metrics row (kMetricsColumns order) and the evaluation episodes' returns at env_steps.
  void add_evaluation(const std::vector<double>& row, int64_t env_steps,
                      const std::vector<double>& episode_returns);
  void write_summary(const nlohmann::json& summary) const;

  // Everything written so far, as text, for checkpoints; restore() rewrites both files from it.
  std::string state() const;
  void restore(const std::string& state);
  const std::vector<std::vector<double>>& rows() const { return rows_; }

 private:
  void flush() const;

  std::string dir_;
  std::vector<std::vector<double>> rows_;
  std::string episodes_csv_;  // body of eval_episodes.csv (without the header)
};

// A double as the shortest text that parses back to the same bits ("%.17g").
std::string format_number(double v);

}  // namespace orthorl::rl
