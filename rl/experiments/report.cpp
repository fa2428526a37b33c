#include "rl/experiments/report.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string_view>
#include <tuple>

#include "rl/core/run_layout.hpp"
#include "tensor/atomic_file.hpp"
#include "tensor/error.hpp"

namespace orthorl::rl {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// One finished run, as the report needs it: T = metrics.csv rows.
struct RunData {
  int seed = 0;
  double final_return = 0;
  std::vector<double> env_steps;    // (T)
  std::vector<double> eval_return;  // (T) eval_return_mean
  std::vector<double> rank;         // (T) normalized_effective_rank
  std::vector<double> z_norm;       // (T) mean ||z|| of the evaluation's features (NaN when
  std::vector<double> h_norm;       // (T) and ||h||; metrics.csv lacks the columns: older runs)
  int width = 0;                    // summary.json's k, the bottleneck width (D for the
                                    // baseline); 0 when it does not say
};

// A variant directory's name, parsed (rl/core/run_layout.hpp).
struct Variant {
  std::string projection;  // none, fixed, trainable or gaussian
  int k = 0;               // 0 for the baseline
  std::string setting;     // the sweep's --grid values, or empty
  // The variant without its setting, as the run's own summary.json names it.
  std::string base() const { return variant_name(projection, k); }
};

// The finished runs of one (env, variant), by seed.
struct Group {
  std::string env, variant;
  Variant parsed;
  std::vector<RunData> runs;
};

// Table order: env, setting, then the baseline, then projection and k.
using GroupKey = std::tuple<std::string, std::string, bool, std::string, int>;

// Settings in the order of their values, axis by axis ("key=value+key=value"): numbers
// numerically (encoder_width=64 before 128) and before words, words as text.
bool setting_less(std::string_view a, std::string_view b) {
  while (!a.empty() && !b.empty()) {
    const std::string_view pa = a.substr(0, a.find('+')), pb = b.substr(0, b.find('+'));
    if (pa != pb) {
      const size_t ea = pa.find('='), eb = pb.find('=');
      if (pa.substr(0, ea) != pb.substr(0, eb)) return pa < pb;
      const std::string_view va = pa.substr(ea + 1), vb = pb.substr(eb + 1);
      const auto number = [](std::string_view v, double& x) {
        const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), x);
        return ec == std::errc() && end == v.data() + v.size();
      };
      double x = 0, y = 0;
      const bool nx = number(va, x), ny = number(vb, y);
      if (nx != ny) return nx;
      if (nx && x != y) return x < y;
      return va < vb;
    }
    a.remove_prefix(std::min(a.size(), pa.size() + 1));
    b.remove_prefix(std::min(b.size(), pb.size() + 1));
  }
  return a.size() < b.size();
}

struct GroupLess {
  bool operator()(const GroupKey& a, const GroupKey& b) const {
    if (std::get<0>(a) != std::get<0>(b)) return std::get<0>(a) < std::get<0>(b);
    if (std::get<1>(a) != std::get<1>(b)) return setting_less(std::get<1>(a), std::get<1>(b));
    return std::tie(std::get<2>(a), std::get<3>(a), std::get<4>(a)) <
           std::tie(std::get<2>(b), std::get<3>(b), std::get<4>(b));
  }
};
using Groups = std::map<GroupKey, Group, GroupLess>;

// "none" -> (none, 0); "<projection>-k<k>" -> (projection, k); either followed by
// "+<setting>"; anything else is not a variant.
std::optional<Variant> parse_variant(const std::string& name) {
  const size_t plus = name.find('+');
  Variant v;
  if (plus != std::string::npos) {
    v.setting = name.substr(plus + 1);
    if (v.setting.empty() || v.setting.find('=') == std::string::npos) return std::nullopt;
  }
  const std::string base = name.substr(0, plus);
  if (base == "none") {
    v.projection = "none";
    return v;
  }
  const size_t at = base.rfind("-k");
  if (at == std::string::npos || at == 0) return std::nullopt;
  v.projection = base.substr(0, at);
  if (!std::all_of(v.projection.begin(), v.projection.end(),
                   [](char c) { return c >= 'a' && c <= 'z'; }))
    return std::nullopt;
  const char* end = base.data() + base.size();
  const auto [p, ec] = std::from_chars(base.data() + at + 2, end, v.k);
  if (ec != std::errc() || p != end || v.k < 1 || v.base() != base) return std::nullopt;
  return v;
}

// "seed<s>" -> s.
std::optional<int> parse_seed(const std::string& name) {
  if (name.rfind("seed", 0) != 0) return std::nullopt;
  int s = 0;
  const char* end = name.data() + name.size();
  const auto [p, ec] = std::from_chars(name.data() + 4, end, s);
  if (ec != std::errc() || p != end || "seed" + std::to_string(s) != name) return std::nullopt;
  return s;
}

// A metrics.csv cell: a number, "nan", or empty (no value).
double parse_cell(std::string_view cell, const std::string& path, int line) {
  if (cell.empty()) return kNaN;
  double v = 0;
  const auto [p, ec] = std::from_chars(cell.data(), cell.data() + cell.size(), v);
  ORTHORL_CHECK_INPUT(ec == std::errc() && p == cell.data() + cell.size(),
                      "report: " + path + " line " + std::to_string(line) + ": '" +
                          std::string(cell) + "' is not a number");
  return v;
}

std::vector<std::string_view> split(std::string_view line, char sep) {
  std::vector<std::string_view> out;
  for (size_t start = 0;;) {
    const size_t end = line.find(sep, start);
    out.push_back(line.substr(start, end - start));
    if (end == std::string_view::npos) return out;
    start = end + 1;
  }
}

// The columns of metrics.csv that the report reads, found by their header names.
void read_metrics(const std::string& path, RunData& run) {
  ORTHORL_CHECK_INPUT(fs::exists(path), "report: " + path + " is missing; a finished run has one");
  const std::string text = read_file(path);
  std::vector<std::string_view> lines = split(text, '\n');
  if (!lines.empty() && lines.back().empty()) lines.pop_back();
  ORTHORL_CHECK_INPUT(!lines.empty(), "report: " + path + " is empty; expected a header and rows");
  const std::vector<std::string_view> header = split(lines[0], ',');
  auto column = [&](std::string_view name) {
    const auto it = std::find(header.begin(), header.end(), name);
    ORTHORL_CHECK_INPUT(it != header.end(),
                        "report: " + path + " has no column '" + std::string(name) + "'");
    return size_t(it - header.begin());
  };
  const size_t steps = column("env_steps"), ret = column("eval_return_mean"),
               rank = column("normalized_effective_rank");
  // The feature norms came later than the other columns: a run without them has NaN there.
  const auto optional_column = [&](std::string_view name) {
    const auto it = std::find(header.begin(), header.end(), name);
    return it == header.end() ? std::optional<size_t>() : size_t(it - header.begin());
  };
  const std::optional<size_t> z_norm = optional_column("z_norm"),
                              h_norm = optional_column("h_norm");
  for (size_t i = 1; i < lines.size(); ++i) {
    const std::vector<std::string_view> cells = split(lines[i], ',');
    ORTHORL_CHECK_INPUT(cells.size() == header.size(),
                        "report: " + path + " line " + std::to_string(i + 1) + " has " +
                            std::to_string(cells.size()) + " fields; expected " +
                            std::to_string(header.size()));
    run.env_steps.push_back(parse_cell(cells[steps], path, int(i + 1)));
    run.eval_return.push_back(parse_cell(cells[ret], path, int(i + 1)));
    run.rank.push_back(parse_cell(cells[rank], path, int(i + 1)));
    run.z_norm.push_back(z_norm ? parse_cell(cells[*z_norm], path, int(i + 1)) : kNaN);
    run.h_norm.push_back(h_norm ? parse_cell(cells[*h_norm], path, int(i + 1)) : kNaN);
  }
}

// A run directory: its data once summary.json says it finished, otherwise nothing.
std::optional<RunData> read_run(const std::string& dir, const std::string& env,
                                const std::string& variant, int seed) {
  const std::string path = dir + "/summary.json";
  if (!fs::exists(path)) return std::nullopt;
  json s;
  try {
    s = json::parse(read_file(path));
  } catch (const json::parse_error& e) {
    throw InputError("report: " + path + " is not valid JSON (" + e.what() + ")");
  }
  ORTHORL_CHECK_INPUT(s.is_object(), "report: " + path + " is not a JSON object");
  if (s.value("status", std::string()) != "finished") return std::nullopt;
  // A summary that names another env or variant is a run in the wrong place (a run knows its
  // variant without the sweep's setting).
  for (const auto& [key, expected] : {std::pair{"env", env}, std::pair{"variant", variant}})
    ORTHORL_CHECK_INPUT(!s.contains(key) || s[key] == expected,
                        "report: " + path + " says " + key + " = " + s[key].dump() +
                            " but lies in " + "the directory of " + expected);
  const json& f = s.contains("final_eval_return") ? s["final_eval_return"] : json();
  ORTHORL_CHECK_INPUT(
      f.is_number() && std::isfinite(f.get<double>()),
      "report: " + path + " has final_eval_return = " + f.dump() + "; expected a finite number");
  RunData run;
  run.seed = seed;
  run.final_return = f.get<double>();
  if (s.contains("k") && s["k"].is_number_integer()) run.width = s["k"].get<int>();
  read_metrics(dir + "/metrics.csv", run);
  return run;
}

// Every run directory <sweep>/<env>/<variant>/seed<s>, in sorted order.
std::vector<fs::path> sorted_subdirs(const fs::path& dir) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_directory()) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

// The finished runs of one sweep directory, added to groups, of the variants asked for (all if
// none are) and adding each variant seen to `seen`; a run whose (env, variant, seed) an earlier
// directory already gave is refused, naming both (`from` holds where each came from).
void scan_sweep(const std::string& sweep, const std::vector<std::string>& variants, Report& report,
                Groups& groups, std::map<std::string, std::string>& from,
                std::set<std::string>& seen) {
  ORTHORL_CHECK_INPUT(fs::is_directory(sweep), "report: sweep directory '" + sweep +
                                                   "' does not exist or is not a directory");
  int run_dirs = 0, finished = 0, skipped = 0;  // skipped: variant directories not asked for
  for (const fs::path& env_dir : sorted_subdirs(sweep)) {
    const std::string env = env_dir.filename().string();
    for (const fs::path& variant_dir : sorted_subdirs(env_dir)) {
      const std::string variant = variant_dir.filename().string();
      const auto parsed = parse_variant(variant);
      if (!parsed) continue;
      seen.insert(variant);
      if (!variants.empty() &&
          std::find(variants.begin(), variants.end(), variant) == variants.end()) {
        ++skipped;
        continue;
      }
      Group g{env, variant, *parsed, {}};
      std::vector<std::pair<int, fs::path>> seeds;
      for (const fs::path& seed_dir : sorted_subdirs(variant_dir))
        if (const auto s = parse_seed(seed_dir.filename().string()))
          seeds.emplace_back(*s, seed_dir);
      std::sort(seeds.begin(), seeds.end());
      for (const auto& [seed, dir] : seeds) {
        ++run_dirs;
        auto run = read_run(dir.string(), env, parsed->base(), seed);
        if (!run) {
          report.unfinished.push_back(dir.string());
          continue;
        }
        const std::string cell = env + "/" + variant + "/seed" + std::to_string(seed);
        const auto [at, fresh] = from.emplace(cell, sweep);
        ORTHORL_CHECK_INPUT(fresh, "report: " + cell + " is in both '" + at->second + "' and '" +
                                       sweep + "'; accepted: sweeps whose runs do not overlap");
        g.runs.push_back(std::move(*run));
      }
      finished += int(g.runs.size());
      if (g.runs.empty()) continue;
      const Variant& v = g.parsed;
      Group& into =
          groups
              .try_emplace(GroupKey{env, v.setting, v.projection != "none", v.projection, v.k},
                           Group{env, variant, v, {}})
              .first->second;
      for (RunData& r : g.runs) into.runs.push_back(std::move(r));
      std::sort(into.runs.begin(), into.runs.end(),
                [](const RunData& a, const RunData& b) { return a.seed < b.seed; });
    }
  }
  report.finished_runs += finished;
  ORTHORL_CHECK_INPUT(run_dirs + skipped > 0,
                      "report: sweep directory '" + sweep +
                          "' holds no run directories "
                          "(<env>/<variant>/seed<s>/); expected the output of `orthorl sweep`");
  ORTHORL_CHECK_INPUT(finished > 0 || run_dirs == 0,
                      "report: none of the " + std::to_string(run_dirs) + " runs in '" + sweep +
                          "' has finished (no summary.json with status \"finished\")");
}

// IQM and interval over seeds at every evaluation point of one metrics column; NaN where a seed
// has no finite value.
std::vector<Interval> curve(const Group& g, std::vector<double> RunData::*column,
                            const BootstrapOptions& options) {
  const size_t T = (g.runs[0].*column).size();
  std::vector<Scores> points;
  std::vector<size_t> at;
  for (size_t t = 0; t < T; ++t) {
    Scores p(Eigen::Index(g.runs.size()), 1);
    bool finite = true;
    for (size_t r = 0; r < g.runs.size(); ++r) {
      p(Eigen::Index(r), 0) = (g.runs[r].*column)[t];
      finite = finite && std::isfinite(p(Eigen::Index(r), 0));
    }
    if (!finite) continue;
    points.push_back(std::move(p));
    at.push_back(t);
  }
  std::vector<Interval> out(T, Interval{kNaN, kNaN, kNaN});
  if (points.empty()) return out;
  const std::vector<Interval> ci = stratified_bootstrap_curve(points, Aggregate::kIqm, options);
  for (size_t i = 0; i < at.size(); ++i) out[at[i]] = ci[i];
  return out;
}

// The runs of a variant share their evaluation points, or they are not one experiment.
void check_shared_steps(const Group& g) {
  for (const RunData& r : g.runs)
    ORTHORL_CHECK_INPUT(r.env_steps == g.runs[0].env_steps,
                        "report: runs of " + g.env + "/" + g.variant +
                            " disagree on env_steps (seed" + std::to_string(g.runs[0].seed) +
                            " has " + std::to_string(g.runs[0].env_steps.size()) +
                            " evaluations, seed" + std::to_string(r.seed) + " has " +
                            std::to_string(r.env_steps.size()) +
                            " or other steps); refusing to mix runs of different configs");
}

json interval_json(const Interval& i) {
  return {{"iqm", i.point}, {"ci_low", i.low}, {"ci_high", i.high}};
}

json curve_json(const std::vector<Interval>& c) {
  json out = {{"iqm", json::array()}, {"ci_low", json::array()}, {"ci_high", json::array()}};
  for (const Interval& i : c) {
    out["iqm"].push_back(i.point);
    out["ci_low"].push_back(i.low);
    out["ci_high"].push_back(i.high);
  }
  return out;
}

json k_json(const std::string& projection, int k) {
  return projection == "none" ? json(nullptr) : json(k);
}

// The width that turns a curve's normalised rank back into k_eff: the runs' own (summary.json),
// else a fixed variant's k; null for a baseline whose summaries do not say.
json bottleneck_width(const Group& g) {
  if (g.runs[0].width > 0) return g.runs[0].width;
  return g.parsed.projection == "none" ? json(nullptr) : json(g.parsed.k);
}

// The setting whose baseline a setting's fixed variants are held against: a non-qr B's
// setting ends in "projection_init=<init>" (rl/experiments/sweep.cpp), and the baseline, which
// draws no B, runs in the setting without it.
std::string baseline_setting(const std::string& setting) {
  const size_t at = setting.rfind("projection_init=");
  if (at == std::string::npos || (at > 0 && setting[at - 1] != '+')) return setting;
  return setting.substr(0, at == 0 ? 0 : at - 1);
}

// k_min of one env and setting from its table rows.
EnvKMin env_k_min(const std::string& env, const std::string& setting,
                  const std::vector<ReportRow>& table) {
  EnvKMin out{env, setting, std::nullopt, std::nullopt, "", 0};
  std::vector<KScore> fixed;
  const std::string base = baseline_setting(setting);
  for (const ReportRow& r : table) {
    const bool baseline = r.projection == "none" && r.setting == base;
    const bool bottleneck = r.projection == "fixed" && r.setting == setting;
    if (r.env != env || !(baseline || bottleneck)) continue;
    if (baseline) out.baseline = r.iqm;
    if (bottleneck) fixed.push_back({r.k, r.iqm});
    const int n = int(r.seeds.size());
    out.fewest_seeds = out.fewest_seeds == 0 ? n : std::min(out.fewest_seeds, n);
  }
  if (!out.baseline) {
    out.note = "no baseline (none) runs";
  } else if (fixed.empty()) {
    out.note = "no fixed-projection runs";
  } else {
    out.k_min = k_min(*out.baseline, fixed);
    if (!out.k_min) out.note = "no fixed k recovers the baseline";
  }
  return out;
}

// {variant: runs x tasks} over the envs in order and the seeds finished in all of them.
json rliable_scores(const Groups& groups, const std::vector<std::string>& envs, json& meta) {
  std::map<std::string, std::map<std::string, const Group*>> by_variant;  // variant -> env -> group
  for (const auto& [key, g] : groups) by_variant[g.variant][g.env] = &g;
  json scores = json::object();
  meta = {{"tasks", envs}, {"seeds", json::object()}, {"omitted", json::array()}};
  for (const auto& [variant, per_env] : by_variant) {
    if (per_env.size() != envs.size()) {
      meta["omitted"].push_back(variant);
      continue;
    }
    // Seeds finished in every env.
    std::vector<int> common;
    for (const RunData& r : per_env.begin()->second->runs) common.push_back(r.seed);
    for (const auto& [env, g] : per_env)
      std::erase_if(common, [&](int s) {
        return std::none_of(g->runs.begin(), g->runs.end(),
                            [&](const RunData& r) { return r.seed == s; });
      });
    json rows = json::array();
    for (int s : common) {
      json row = json::array();
      for (const std::string& env : envs)
        for (const RunData& r : per_env.at(env)->runs)
          if (r.seed == s) row.push_back(r.final_return);
      rows.push_back(row);
    }
    scores[variant] = rows;
    meta["seeds"][variant] = common;
  }
  return scores;
}

}  // namespace

Report write_report(const std::string& sweep_dir, const ReportOptions& options) {
  return write_report(std::vector<std::string>{sweep_dir}, sweep_dir, options);
}

Report write_report(const std::vector<std::string>& sweep_dirs, const std::string& out_dir,
                    const ReportOptions& options) {
  ORTHORL_CHECK_INPUT(!sweep_dirs.empty(), "report: no sweep directory given");
  Report report;
  report.variants = options.variants;
  Groups groups;
  std::map<std::string, std::string> from;
  std::set<std::string> seen;
  for (const std::string& dir : sweep_dirs)
    scan_sweep(dir, options.variants, report, groups, from, seen);
  for (const std::string& v : options.variants) {
    if (seen.count(v)) continue;
    std::string accepted;
    for (const std::string& s : seen) accepted += (accepted.empty() ? "" : ", ") + s;
    throw InputError("report: no sweep directory holds variant '" + v + "'; accepted: " + accepted);
  }
  ORTHORL_CHECK_INPUT(!groups.empty(), "report: none of the variants asked for has a finished run");
  std::vector<std::string> envs;
  std::vector<std::pair<std::string, std::string>> cells;  // (env, setting), in table order
  for (const auto& [key, g] : groups) {
    if (envs.empty() || envs.back() != g.env) envs.push_back(g.env);
    if (cells.empty() || cells.back() != std::pair{g.env, g.parsed.setting})
      cells.emplace_back(g.env, g.parsed.setting);
  }

  // The table: final scores, IQM and interval per (env, variant).
  json table = json::array();
  for (const auto& [key, g] : groups) {
    ReportRow row{g.env, g.variant, g.parsed.projection, g.parsed.k, g.parsed.setting, {}, {},
                  {},    ""};
    Scores s(Eigen::Index(g.runs.size()), 1);
    for (size_t r = 0; r < g.runs.size(); ++r) {
      row.seeds.push_back(g.runs[r].seed);
      row.scores.push_back(g.runs[r].final_return);
      s(Eigen::Index(r), 0) = g.runs[r].final_return;
    }
    row.iqm = stratified_bootstrap(s, Aggregate::kIqm, options.bootstrap);
    row.caveat = few_runs_caveat(int(g.runs.size()), options.bootstrap.confidence);
    table.push_back({{"env", row.env},
                     {"variant", row.variant},
                     {"projection", row.projection},
                     {"k", k_json(row.projection, row.k)},
                     {"setting", row.setting},
                     {"n_seeds", row.seeds.size()},
                     {"seeds", row.seeds},
                     {"final_scores", row.scores},
                     {"iqm", row.iqm.point},
                     {"ci_low", row.iqm.low},
                     {"ci_high", row.iqm.high},
                     {"caveat", row.caveat}});
    report.table.push_back(std::move(row));
  }

  // k_min per env and setting against its baseline, over the fixed-projection variants.
  json k_min = json::object();
  for (const auto& [env, setting] : cells) {
    EnvKMin m = env_k_min(env, setting, report.table);
    json candidates = json::array();
    for (const ReportRow& r : report.table)
      if (r.env == env && r.setting == setting && r.projection == "fixed")
        candidates.push_back({{"k", r.k},
                              {"iqm", r.iqm.point},
                              {"ci_low", r.iqm.low},
                              {"ci_high", r.iqm.high},
                              {"recovers", m.baseline && recovers(*m.baseline, r.iqm)}});
    k_min[m.cell()] = {
        {"env", env},
        {"setting", setting},
        {"k_min", m.k_min ? json(*m.k_min) : json(nullptr)},
        {"baseline", m.baseline ? interval_json(*m.baseline) : json(nullptr)},
        {"threshold", m.baseline ? json(recovery_threshold(m.baseline->point)) : json(nullptr)},
        {"candidates", candidates},
        {"note", m.note},
        {"fewest_seeds", m.fewest_seeds},
        {"low_confidence", m.fewest_seeds > 0 && m.low_confidence()},
        {"confidence_note", m.confidence_note()}};
    report.k_min.push_back(std::move(m));
  }

  // Learning, effective-rank and feature-norm curves per (env, variant).
  BootstrapOptions curve_options = options.bootstrap;
  curve_options.resamples = options.curve_resamples;
  json curves = json::array();
  for (const auto& [key, g] : groups) {
    check_shared_steps(g);
    curves.push_back(
        {{"env", g.env},
         {"variant", g.variant},
         {"projection", g.parsed.projection},
         {"k", k_json(g.parsed.projection, g.parsed.k)},
         {"setting", g.parsed.setting},
         {"bottleneck_width", bottleneck_width(g)},
         {"n_seeds", g.runs.size()},
         {"env_steps", g.runs[0].env_steps},
         {"eval_return", curve_json(curve(g, &RunData::eval_return, curve_options))},
         {"normalized_effective_rank", curve_json(curve(g, &RunData::rank, curve_options))},
         {"z_norm", curve_json(curve(g, &RunData::z_norm, curve_options))},
         {"h_norm", curve_json(curve(g, &RunData::h_norm, curve_options))}});
  }

  // The three files.
  json rliable_meta;
  const json rliable = rliable_scores(groups, envs, rliable_meta);
  const BootstrapOptions& b = options.bootstrap;
  const json out = {
      {"sweep", sweep_dirs.size() == 1 ? json(sweep_dirs[0]) : json(sweep_dirs)},
      {"statistic", "IQM (25% trimmed mean) over seeds, stratified-bootstrap percentile interval"},
      {"bootstrap",
       {{"resamples", b.resamples},
        {"curve_resamples", options.curve_resamples},
        {"confidence", b.confidence},
        {"seed", b.seed}}},
      {"recovery_rule", "IQM_k >= IQM_none - 0.05 |IQM_none| and the intervals intersect"},
      {"runs", {{"finished", report.finished_runs}, {"unfinished", report.unfinished}}},
      {"variants", report.variants.empty() ? json("all") : json(report.variants)},
      {"envs", envs},
      {"table", table},
      {"k_min", k_min},
      {"curves", curves},
      {"rliable", rliable_meta}};
  fs::create_directories(out_dir);
  atomic_write_file(out_dir + "/report.json", out.dump(1) + "\n");
  atomic_write_file(out_dir + "/scores_rliable.json", rliable.dump(1) + "\n");
  atomic_write_file(out_dir + "/report.md", format_report_markdown(report));
  return report;
}

}  // namespace orthorl::rl
