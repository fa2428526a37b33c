#include "rl/core/run_writer.hpp"

#include <cstdio>
#include <sstream>

#include "tensor/atomic_file.hpp"

namespace orthorl::rl {

std::string format_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

double MetricsRow::at(std::string_view name) const {
  for (size_t i = 0; i < names_.size(); ++i)
    if (names_[i] == name) return values_[i];
  throw std::invalid_argument("metrics row has no column '" + std::string(name) + "'");
}

void RunWriter::write_config(const nlohmann::json& config) const {
  if (enabled()) atomic_write_file(dir_ + "/config.json", config.dump(2) + "\n");
}

void RunWriter::add_evaluation(const MetricsRow& row, int64_t env_steps,
                               const std::vector<double>& episode_returns) {
  if (rows_.empty()) columns_ = row.names();
  ORTHORL_CHECK(row.names() == columns_,
                "RunWriter: a metrics row's columns differ from the first row's");
  rows_.push_back(row.values());
  for (size_t e = 0; e < episode_returns.size(); ++e)
    episodes_csv_ += std::to_string(env_steps) + "," + std::to_string(e) + "," +
                     format_number(episode_returns[e]) + "\n";
  flush();
}

void RunWriter::flush() const {
  if (!enabled()) return;
  std::string csv;
  for (size_t c = 0; c < columns_.size(); ++c) csv += (c ? "," : "") + columns_[c];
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

void RunWriter::archive(Archive& ar) {
  // Columns as one comma-joined string, rows as one flat vector of their values.
  std::string columns;
  for (size_t c = 0; c < columns_.size(); ++c) columns += (c ? "," : "") + columns_[c];
  std::vector<double> values;
  for (const auto& row : rows_) values.insert(values.end(), row.begin(), row.end());
  ar("columns", columns)("values", values)("episodes", episodes_csv_);
  if (!ar.reading()) return;
  columns_.clear();
  std::stringstream ss(columns);
  for (std::string name; std::getline(ss, name, ',');) columns_.push_back(name);
  const size_t width = columns_.size();
  if (width == 0 ? !values.empty() : values.size() % width != 0)
    ar.fail("values", std::to_string(values.size()) + " values do not fill rows of " +
                          std::to_string(width) + " columns");
  rows_.clear();
  for (size_t i = 0; i < values.size(); i += width)
    rows_.emplace_back(values.begin() + long(i), values.begin() + long(i + width));
  flush();
}

}  // namespace orthorl::rl
