#include "rl/run_writer.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "rl/run_layout.hpp"
#include "tensor/atomic_file.hpp"

namespace orthorl::rl {

std::string format_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

RunWriter::RunWriter(std::string dir) : dir_(std::move(dir)) {
  if (enabled()) std::filesystem::create_directories(dir_ + "/checkpoint");
}

void RunWriter::write_config(const nlohmann::json& config) const {
  if (enabled()) atomic_write_file(dir_ + "/config.json", config.dump(2) + "\n");
}

void RunWriter::add_evaluation(const std::vector<double>& row, int64_t env_steps,
                               const std::vector<double>& episode_returns) {
  rows_.push_back(row);
  for (size_t e = 0; e < episode_returns.size(); ++e)
    episodes_csv_ += std::to_string(env_steps) + "," + std::to_string(e) + "," +
                     format_number(episode_returns[e]) + "\n";
  flush();
}

void RunWriter::flush() const {
  if (!enabled()) return;
  std::string csv;
  for (size_t c = 0; c < kMetricsColumns.size(); ++c) csv += std::string(c ? "," : "") + kMetricsColumns[c];
  csv += "\n";
  for (const auto& row : rows_) {
    for (size_t c = 0; c < row.size(); ++c) csv += (c ? "," : "") + format_number(row[c]);
    csv += "\n";
  }
  atomic_write_file(dir_ + "/metrics.csv", csv);
  atomic_write_file(dir_ + "/eval_episodes.csv", "env_steps,episode,return\n" + episodes_csv_);
}

void RunWriter::write_summary(const nlohmann::json& summary) const {
  if (enabled()) atomic_write_file(dir_ + "/summary.json", summary.dump(2) + "\n");
}

std::string RunWriter::state() const {
  // Numbers as round-trip text: JSON has no NaN, and metrics use NaN for "no value yet".
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& row : rows_) {
    nlohmann::json r = nlohmann::json::array();
    for (double v : row) r.push_back(format_number(v));
    rows.push_back(r);
  }
  return nlohmann::json{{"rows", rows}, {"episodes", episodes_csv_}}.dump();
}

void RunWriter::restore(const std::string& state) {
  const auto j = nlohmann::json::parse(state);
  rows_.clear();
  for (const auto& r : j.at("rows")) {
    std::vector<double> row;
    for (const auto& v : r) row.push_back(std::strtod(v.get<std::string>().c_str(), nullptr));
    rows_.push_back(row);
  }
  episodes_csv_ = j.at("episodes").get<std::string>();
  flush();
}

}  // namespace orthorl::rl
