// The report as text: the terminal's aligned table and report.md's Markdown, with the caveats and
// each k_min in words.
#include "rl/experiments/report.hpp"

#include <algorithm>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

namespace orthorl::rl {

namespace {

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

std::string k_text(const ReportRow& r) {
  return r.projection == "none" ? "-" : std::to_string(r.k);
}

std::string k_min_text(const EnvKMin& m) {
  std::string s = m.k_min ? std::to_string(*m.k_min) : "none (" + m.note + ")";
  if (const std::string why = m.confidence_note(); !why.empty())
    s += " (low confidence: " + why + ")";
  return s;
}

// The caveats of the table, each once, with the cells it applies to (or "every cell").
std::vector<std::string> caveat_lines(const Report& report) {
  std::vector<std::pair<std::string, std::vector<std::string>>> caveats;  // caveat -> cells
  for (const ReportRow& r : report.table) {
    if (r.caveat.empty()) continue;
    auto it = std::find_if(caveats.begin(), caveats.end(),
                           [&](const auto& c) { return c.first == r.caveat; });
    if (it == caveats.end()) it = caveats.insert(caveats.end(), {r.caveat, {}});
    it->second.push_back(r.env + "/" + r.variant);
  }
  std::vector<std::string> lines;
  for (const auto& [caveat, cells] : caveats) {
    std::string where;
    if (cells.size() == report.table.size()) {
      where = "every cell";
    } else {
      for (const std::string& c : cells) where += (where.empty() ? "" : ", ") + c;
    }
    lines.push_back(where + ": " + caveat);
  }
  return lines;
}

// Whether the table has a --grid setting column.
bool has_settings(const Report& report) {
  return std::any_of(report.table.begin(), report.table.end(),
                     [](const ReportRow& r) { return !r.setting.empty(); });
}

// The run counts, and the variants the report was limited to, if it was.
std::string runs_line(const Report& report) {
  std::string s = std::to_string(report.finished_runs) + " runs finished, " +
                  std::to_string(report.unfinished.size()) + " unfinished";
  if (report.variants.empty()) return s;
  s += ", of the variants";
  for (size_t i = 0; i < report.variants.size(); ++i)
    s += (i == 0 ? " " : ", ") + report.variants[i];
  return s + " (--variants)";
}

}  // namespace

std::string EnvKMin::cell() const { return setting.empty() ? env : env + "+" + setting; }

std::string EnvKMin::confidence_note() const {
  if (fewest_seeds == 0 || !low_confidence()) return "";
  const std::string seeds = std::to_string(fewest_seeds) + (fewest_seeds == 1 ? " seed" : " seeds");
  return "its cells have as few as " + seeds + ", fewer than the paper's protocol of " +
         std::to_string(kProtocolSeeds);
}

std::string format_report(const Report& report) {
  const bool settings = has_settings(report);
  size_t width = 7;  // "setting"
  for (const ReportRow& r : report.table) width = std::max(width, r.setting.size());
  std::string out;
  char line[256];
  auto setting_column = [&](const std::string& s) {
    return settings ? s + std::string(width + 1 - s.size(), ' ') : std::string();
  };
  std::snprintf(line, sizeof line, "%-20s %s%-10s %4s %6s %10s %10s %10s\n", "env",
                setting_column("setting").c_str(), "projection", "k", "seeds", "IQM", "CI low",
                "CI high");
  out += line;
  for (const ReportRow& r : report.table) {
    std::snprintf(line, sizeof line, "%-20s %s%-10s %4s %6zu %10s %10s %10s\n", r.env.c_str(),
                  setting_column(r.setting).c_str(), r.projection.c_str(), k_text(r).c_str(),
                  r.seeds.size(), number(r.iqm.point).c_str(), number(r.iqm.low).c_str(),
                  number(r.iqm.high).c_str());
    out += line;
  }
  for (const std::string& c : caveat_lines(report)) out += "caveat, " + c + "\n";
  out += "\n";
  for (const EnvKMin& m : report.k_min)
    out += "k_min " + m.cell() + ": " + k_min_text(m) + "\n";
  out += runs_line(report) + "\n";
  return out;
}

std::string format_report_markdown(const Report& report) {
  const bool settings = has_settings(report);
  std::string out = settings ? "| env | setting | projection | k | seeds | IQM | CI low | CI high |\n"
                               "|---|---|---|---:|---:|---:|---:|---:|\n"
                             : "| env | projection | k | seeds | IQM | CI low | CI high |\n"
                               "|---|---|---:|---:|---:|---:|---:|\n";
  for (const ReportRow& r : report.table)
    out += "| " + r.env + " | " + (settings ? r.setting + " | " : "") + r.projection + " | " +
           k_text(r) + " | " + std::to_string(r.seeds.size()) + " | " + number(r.iqm.point) +
           " | " + number(r.iqm.low) + " | " + number(r.iqm.high) + " |\n";
  out += "\n";
  for (const std::string& c : caveat_lines(report)) out += "Caveat, " + c + ".\n\n";
  for (const EnvKMin& m : report.k_min)
    out += "- k_min " + m.cell() + ": " + k_min_text(m) + "\n";
  out += "\n" + runs_line(report) + ".\n";
  return out;
}

std::string few_seeds_note(int seeds) {
  if (seeds >= kProtocolSeeds) return "";
  return "This sweep ran " + std::to_string(seeds) + (seeds == 1 ? " seed" : " seeds") +
         " per k; the README's headline k_min comes from " + std::to_string(kProtocolSeeds) +
         ", the paper's protocol. " + few_runs_caveat(seeds, kDefaultConfidence) +
         ". k_min compares each k's interval with the baseline's, so one seed that learns late "
         "can move k_min either way: rerun with more seeds (--seeds " +
         std::to_string(kProtocolSeeds) + ") for the paper's figure.";
}

}  // namespace orthorl::rl
