// RunWriter: the files of one run directory (layout in rl/core/run_layout.hpp), each rewritten
// atomically whole, so that a run killed at any moment leaves only complete files.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "tensor/archive.hpp"

namespace orthorl::rl {

// One metrics row: named values in column order. The CSV header is the names of the first row;
// every later row must have the same names in the same order.
class MetricsRow {
 public:
  void set(std::string_view name, double value) {
    names_.emplace_back(name);
    values_.push_back(value);
  }
  const std::vector<std::string>& names() const { return names_; }
  const std::vector<double>& values() const { return values_; }
  double at(std::string_view name) const;  // throws naming the missing column

 private:
  std::vector<std::string> names_;
  std::vector<double> values_;
};

class RunWriter {
 public:
  // An empty dir writes nothing (tests and benchmarks); otherwise the directory must exist.
  explicit RunWriter(std::string dir) : dir_(std::move(dir)) {}

  bool enabled() const { return !dir_.empty(); }
  const std::string& dir() const { return dir_; }

  void write_config(const nlohmann::json& config) const;
  // One metrics row and the evaluation episodes' returns at env_steps.
  void add_evaluation(const MetricsRow& row, int64_t env_steps,
                      const std::vector<double>& episode_returns);
  void write_summary(const nlohmann::json& summary) const;

  const std::vector<std::string>& columns() const { return columns_; }
  const std::vector<std::vector<double>>& rows() const { return rows_; }

  // Everything written so far, for checkpoints; reading rewrites both CSV files from it.
  void archive(Archive& ar);

 private:
  void flush() const;

  std::string dir_;
  std::vector<std::string> columns_;
  std::vector<std::vector<double>> rows_;
  std::string episodes_csv_;  // body of eval_episodes.csv (without the header)
};

// A double as the shortest text that parses back to the same bits ("%.17g").
std::string format_number(double v);

}  // namespace orthorl::rl
