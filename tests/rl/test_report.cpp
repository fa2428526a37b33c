#include <doctest/doctest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "rl/core/run_layout.hpp"
#include "rl/experiments/report.hpp"
#include "tensor/atomic_file.hpp"
#include "tests/scratch.hpp"

using namespace orthorl;
using namespace orthorl::rl;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {
// One tolerance for statistics recomputed by hand from the synthetic scores.
constexpr double kTol = 1e-12;
bool near(double a, double b) { return std::abs(a - b) <= kTol * std::max(1.0, std::abs(b)); }

// A fresh scratch directory, removed at the end of the test.
struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& name)
      : path(orthorl::testing::scratch_path("report_" + name)) {
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
  std::string str() const { return path.string(); }
};

// Fixture files are written plainly (no fsync): only the report's own outputs need atomicity.
void write_text(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// metrics.csv with the documented columns: eval returns and normalised ranks per evaluation.
std::string metrics_csv(const std::vector<double>& steps, const std::vector<double>& returns,
                        const std::vector<std::string>& ranks) {
  // The columns a DQN run writes (rl/core/run.cpp, rl/agents/dqn.hpp).
  const std::vector<std::string> columns = {
      "env_steps",        "wall_seconds",    "steps_per_second",
      "eval_return_mean", "eval_return_std", "train_return_mean",
      "train_episodes",   "td_loss",         "q_mean",
      "epsilon",          "effective_rank",  "normalized_effective_rank",
      "z_norm",           "h_norm"};
  std::string csv;
  for (size_t c = 0; c < columns.size(); ++c) csv += std::string(c ? "," : "") + columns[c];
  csv += "\n";
  for (size_t t = 0; t < steps.size(); ++t) {
    std::map<std::string, std::string> v = {{"env_steps", std::to_string(int64_t(steps[t]))},
                                            {"wall_seconds", "1.5"},
                                            {"steps_per_second", "1000"},
                                            {"eval_return_mean", std::to_string(returns[t])},
                                            {"eval_return_std", "1"},
                                            {"train_return_mean", "nan"},
                                            {"train_episodes", "0"},
                                            {"td_loss", "nan"},
                                            {"q_mean", "0.5"},
                                            {"epsilon", "1"},
                                            {"effective_rank", "3"},
                                            {"normalized_effective_rank", ranks[t]},
                                            {"z_norm", "2"},
                                            {"h_norm", "1"}};
    for (size_t c = 0; c < columns.size(); ++c) csv += (c ? "," : "") + v.at(columns[c]);
    csv += "\n";
  }
  return csv;
}

// One run directory: config.json always; metrics.csv and summary.json when given a status.
void write_run(const std::string& sweep, const std::string& env, const std::string& variant,
               int seed, double final_return, const std::string& status = "finished",
               const std::vector<double>& steps = {1000, 2000, 3000}) {
  const std::string dir = run_dir(sweep, env, variant, seed);
  fs::create_directories(dir + "/checkpoint");
  write_text(dir + "/config.json", "{}\n");
  if (status.empty()) return;
  std::vector<double> returns;
  for (size_t t = 0; t < steps.size(); ++t)
    returns.push_back(final_return * double(t + 1) / double(steps.size()));
  std::vector<std::string> ranks(steps.size(), std::to_string(0.25 + 0.01 * seed));
  // Seed 0 has no rank at the first evaluation: that point of the rank curve is left out.
  if (seed == 0) ranks[0] = "nan";
  write_text(dir + "/metrics.csv", metrics_csv(steps, returns, ranks));
  // A run names its variant without the sweep's --grid setting.
  const std::string base = variant.substr(0, variant.find('+'));
  json summary = {{"env", env},   {"variant", base},   {"status", status},
                  {"seed", seed}, {"env_steps", 3000}, {"final_eval_return", final_return}};
  // The baseline's summaries record its width, k = D, as run_summary() writes it.
  if (base == "none") summary["k"] = 128;
  write_text(dir + "/summary.json", summary.dump(2) + "\n");
}

// Final scores of the synthetic sweep: k = 1 fails, k >= 2 recovers on both envs.
const std::map<std::string, std::map<std::string, std::vector<double>>> kScores = {
    {"CartPole-v1",
     {{"none", {500, 495, 498, 490, 500}},
      {"fixed-k1", {20, 30, 25, 22, 28}},
      {"fixed-k2", {497, 499, 490, 500, 495}},
      {"fixed-k4", {499, 500, 496, 498, 470}},
      {"trainable-k2", {300, 310, 290, 305, 295}}}},
    {"Acrobot-v1",
     {{"none", {-89, -90, -85, -92, -88}},
      {"fixed-k1", {-500, -480, -499, -500, -470}},
      {"fixed-k2", {-91, -93, -87, -90, -89}},
      {"fixed-k4", {-88, -87, -90, -86, -89}}}}};

// The sweep above, with CartPole fixed-k4 seed 4 unfinished and its fixed-k1 seed 4 interrupted.
void write_sweep(const std::string& sweep) {
  write_text(sweep + "/sweep.json", "{}\n");
  for (const auto& [env, variants] : kScores)
    for (const auto& [variant, scores] : variants)
      for (int s = 0; s < int(scores.size()); ++s) {
        std::string status = "finished";
        if (env == "CartPole-v1" && s == 4 && variant == "fixed-k4") status = "";
        if (env == "CartPole-v1" && s == 4 && variant == "fixed-k1") status = "interrupted";
        write_run(sweep, env, variant, s, scores[s], status);
      }
}

ReportOptions fast_options() {
  ReportOptions o;
  o.bootstrap.resamples = 2000;
  o.curve_resamples = 500;
  return o;
}

const ReportRow& row(const Report& r, const std::string& env, const std::string& variant) {
  for (const ReportRow& x : r.table)
    if (x.env == env && x.variant == variant) return x;
  throw std::runtime_error("no row " + env + "/" + variant);
}
}  // namespace

TEST_CASE("report builds the table, k_min and counts unfinished runs from a sweep directory") {
  TempDir dir("table");
  write_sweep(dir.str());
  const Report r = write_report(dir.str(), fast_options());
  REQUIRE(r.table.size() == 9);
  // Envs in byte order, the baseline first, then projection and k.
  CHECK(r.table[0].env == "Acrobot-v1");
  CHECK(r.table[0].variant == "none");
  CHECK(r.table[1].variant == "fixed-k1");
  CHECK(r.table[3].variant == "fixed-k4");
  CHECK(r.table[4].env == "CartPole-v1");
  CHECK(r.table[8].variant == "trainable-k2");
  // Final scores, seeds and the IQM (n = 5 trims one from each end).
  const ReportRow& base = row(r, "CartPole-v1", "none");
  CHECK(base.seeds == std::vector<int>{0, 1, 2, 3, 4});
  CHECK(near(base.iqm.point, (495 + 498 + 500) / 3.0));
  CHECK(base.iqm.low <= base.iqm.point);
  CHECK(base.iqm.point <= base.iqm.high);
  CHECK(row(r, "CartPole-v1", "fixed-k4").seeds.size() == 4);
  CHECK(row(r, "CartPole-v1", "fixed-k1").seeds.size() == 4);
  CHECK(row(r, "CartPole-v1", "fixed-k2").k == 2);
  CHECK(near(row(r, "Acrobot-v1", "none").iqm.point, (-90 - 89 - 88) / 3.0));
  // k_min against each env's baseline, over the fixed variants only.
  REQUIRE(r.k_min.size() == 2);
  CHECK(r.k_min[0].env == "Acrobot-v1");
  CHECK(r.k_min[0].k_min == 2);
  CHECK(r.k_min[1].k_min == 2);
  CHECK(r.finished_runs == 43);
  CHECK(r.unfinished.size() == 2);
  // The printed table names every row and the k_min.
  const std::string text = format_report(r);
  CHECK(text.find("k_min CartPole-v1: 2") != std::string::npos);
  CHECK(text.find("trainable") != std::string::npos);
}

TEST_CASE("report writes report.json, scores_rliable.json and report.md that parse") {
  TempDir dir("files");
  write_sweep(dir.str());
  write_report(dir.str(), fast_options());
  const json rep = json::parse(read_file(dir.str() + "/report.json"));
  CHECK(rep["table"].size() == 9);
  CHECK(rep["envs"] == json({"Acrobot-v1", "CartPole-v1"}));
  CHECK(rep["k_min"]["Acrobot-v1"]["k_min"] == 2);
  CHECK(rep["k_min"]["CartPole-v1"]["candidates"].size() == 3);
  CHECK(rep["table"][0]["k"].is_null());
  // Curves: one per (env, variant), on the shared env_steps; the rank point where seed 0 has
  // no value is null, the others are numbers.
  REQUIRE(rep["curves"].size() == 9);
  const json& c = rep["curves"][4];
  CHECK(c["env"] == "CartPole-v1");
  CHECK(c["env_steps"] == json({1000, 2000, 3000}));
  CHECK(near(c["eval_return"]["iqm"][2].get<double>(), (495 + 498 + 500) / 3.0));
  CHECK(c["normalized_effective_rank"]["iqm"][0].is_null());
  CHECK(c["normalized_effective_rank"]["iqm"][1].is_number());
  CHECK(c["eval_return"]["ci_low"][0].get<double>() <= c["eval_return"]["iqm"][0].get<double>());
  // The feature norms' curves: the runs' z_norm 2 and h_norm 1 at every point.
  CHECK(c["z_norm"]["iqm"] == json({2.0, 2.0, 2.0}));
  CHECK(c["h_norm"]["iqm"] == json({1.0, 1.0, 1.0}));
  // Each curve names its bottleneck width, so that a plot can turn the normalised rank back
  // into k_eff: a variant's k, and for the baseline what its summaries say (D).
  for (const json& curve : rep["curves"])
    CHECK(curve["bottleneck_width"] == (curve["k"].is_null() ? json(128) : curve["k"]));
  // rliable's layout: {variant: runs x tasks}, tasks in env order, seeds finished in every env.
  const json sc = json::parse(read_file(dir.str() + "/scores_rliable.json"));
  CHECK(sc.size() == 4);
  CHECK_FALSE(sc.contains("trainable-k2"));
  CHECK(sc["none"].size() == 5);
  CHECK(sc["none"][0] == json({-89.0, 500.0}));
  CHECK(sc["fixed-k4"].size() == 4);
  CHECK(rep["rliable"]["tasks"] == json({"Acrobot-v1", "CartPole-v1"}));
  CHECK(rep["rliable"]["omitted"] == json({"trainable-k2"}));
  // The Markdown table.
  const std::string md = read_file(dir.str() + "/report.md");
  CHECK(md.rfind("| env | projection | k | seeds | IQM | CI low | CI high |", 0) == 0);
  CHECK(md.find("| CartPole-v1 | fixed | 2 | 5 |") != std::string::npos);
  // Nothing temporary is left behind.
  for (const auto& e : fs::directory_iterator(dir.path))
    CHECK(e.path().filename().string().find(".tmp") == std::string::npos);
}

TEST_CASE("the same sweep and options give the same report bytes") {
  TempDir dir("determinism");
  write_sweep(dir.str());
  write_report(dir.str(), fast_options());
  const std::string first = read_file(dir.str() + "/report.json");
  write_report(dir.str(), fast_options());
  CHECK(read_file(dir.str() + "/report.json") == first);
}

TEST_CASE("report reads runs that predate the feature-norm columns, their norms null") {
  TempDir dir("older");
  write_run(dir.str(), "CartPole-v1", "none", 0, 500);
  write_run(dir.str(), "CartPole-v1", "none", 1, 490);
  // Seed 1 as an older build wrote it: metrics.csv without z_norm and h_norm, the last columns.
  const std::string path = run_dir(dir.str(), "CartPole-v1", "none", 1) + "/metrics.csv";
  std::string older, line;
  std::istringstream rows(read_file(path));
  while (std::getline(rows, line))
    older += line.substr(0, line.rfind(',', line.rfind(',') - 1)) + "\n";
  REQUIRE(older.find("h_norm") == std::string::npos);
  write_text(path, older);
  write_report(dir.str(), fast_options());
  const json rep = json::parse(read_file(dir.str() + "/report.json"));
  const json& c = rep["curves"][0];
  CHECK(near(c["eval_return"]["iqm"][2].get<double>(), 495));
  CHECK(c["h_norm"]["iqm"] == json({nullptr, nullptr, nullptr}));
  CHECK(c["z_norm"]["iqm"] == json({nullptr, nullptr, nullptr}));
}

TEST_CASE("report keeps only the variants asked for, across pooled sweeps, and names the rest") {
  TempDir a("variants_a"), b("variants_b");
  write_sweep(a.str());
  write_text(b.str() + "/sweep.json", "{}\n");
  for (int s = 0; s < 3; ++s) write_run(b.str(), "CartPole-v1", "gaussian-k2", s, 100 + s);
  ReportOptions o = fast_options();
  o.variants = {"none", "fixed-k2", "gaussian-k2"};
  const Report r = write_report({a.str(), b.str()}, a.str() + "/out", o);
  // Acrobot none and fixed-k2, CartPole none, fixed-k2 and gaussian-k2.
  REQUIRE(r.table.size() == 5);
  for (const ReportRow& x : r.table)
    CHECK((x.variant == "none" || x.variant == "fixed-k2" || x.variant == "gaussian-k2"));
  CHECK(row(r, "CartPole-v1", "gaussian-k2").seeds == std::vector<int>{0, 1, 2});
  CHECK(r.k_min[1].k_min == 2);
  // The runs left out are neither counted nor listed unfinished (CartPole fixed-k1, fixed-k4).
  CHECK(r.finished_runs == 5 + 5 + 5 + 5 + 3);
  CHECK(r.unfinished.empty());
  // Every output names the filter; an unfiltered report says "all".
  const std::string out = a.str() + "/out";
  CHECK(json::parse(read_file(out + "/report.json"))["variants"] ==
        json({"none", "fixed-k2", "gaussian-k2"}));
  CHECK(read_file(out + "/report.md")
            .find("23 runs finished, 0 unfinished, of the variants none, fixed-k2, gaussian-k2 "
                  "(--variants).") != std::string::npos);
  CHECK(format_report(r).find("of the variants none, fixed-k2, gaussian-k2") != std::string::npos);
  write_report(a.str(), fast_options());
  CHECK(json::parse(read_file(a.str() + "/report.json"))["variants"] == "all");
  CHECK(read_file(a.str() + "/report.md").find("(--variants)") == std::string::npos);
  // A sweep holding none of them adds nothing and is no error.
  o.variants = {"gaussian-k2"};
  CHECK(write_report({a.str(), b.str()}, a.str() + "/out", o).table.size() == 1);
  o.variants = {"fixed-k3"};
  CHECK_THROWS_WITH_AS(write_report({a.str(), b.str()}, a.str() + "/out", o),
                       "report: no sweep directory holds variant 'fixed-k3'; accepted: fixed-k1, "
                       "fixed-k2, fixed-k4, gaussian-k2, none, trainable-k2",
                       std::invalid_argument);
}

TEST_CASE("report refuses a missing, empty or unfinished sweep directory, naming the path") {
  TempDir dir("bad");
  const std::string missing = dir.str() + "/nope";
  CHECK_THROWS_WITH_AS(
      write_report(missing, fast_options()),
      ("report: sweep directory '" + missing + "' does not exist or is not a directory").c_str(),
      std::invalid_argument);
  CHECK_THROWS_AS(write_report(dir.str(), fast_options()), std::invalid_argument);
  write_run(dir.str(), "CartPole-v1", "none", 0, 0, "");
  CHECK_THROWS_AS(write_report(dir.str(), fast_options()), std::invalid_argument);
}

TEST_CASE("report refuses runs of one variant with different evaluation steps") {
  TempDir dir("mixed");
  write_run(dir.str(), "CartPole-v1", "none", 0, 500);
  write_run(dir.str(), "CartPole-v1", "none", 1, 500, "finished", {1000, 2000});
  CHECK_THROWS_AS(write_report(dir.str(), fast_options()), std::invalid_argument);
}

TEST_CASE("report refuses a malformed summary or a run filed under the wrong variant") {
  TempDir dir("malformed");
  write_run(dir.str(), "CartPole-v1", "none", 0, 500);
  write_text(run_dir(dir.str(), "CartPole-v1", "none", 0) + "/summary.json", "{\"status\":");
  CHECK_THROWS_AS(write_report(dir.str(), fast_options()), std::invalid_argument);
  TempDir moved("moved");
  write_run(moved.str(), "CartPole-v1", "fixed-k2", 0, 500);
  fs::rename(moved.path / "CartPole-v1" / "fixed-k2", moved.path / "CartPole-v1" / "fixed-k3");
  CHECK_THROWS_AS(write_report(moved.str(), fast_options()), std::invalid_argument);
}

TEST_CASE("a report says which cells have too few seeds and flags a k_min below the protocol") {
  TempDir dir("caveats");
  write_text(dir.str() + "/sweep.json", "{}\n");
  // 3 seeds of the baseline and k = 2, 10 of k = 4: k_min is 2, from 3-seed cells.
  for (int s = 0; s < 3; ++s) {
    write_run(dir.str(), "CartPole-v1", "none", s, 490.0 + s);
    write_run(dir.str(), "CartPole-v1", "fixed-k2", s, 488.0 + 2 * s);
  }
  for (int s = 0; s < 10; ++s) write_run(dir.str(), "CartPole-v1", "fixed-k4", s, 480.0 + s);
  const Report r = write_report(dir.str(), fast_options());
  CHECK(row(r, "CartPole-v1", "none").caveat == few_runs_caveat(3, 0.95));
  CHECK(row(r, "CartPole-v1", "fixed-k4").caveat.empty());
  REQUIRE(r.k_min.size() == 1);
  CHECK(r.k_min[0].k_min == 2);
  CHECK(r.k_min[0].fewest_seeds == 3);
  CHECK(r.k_min[0].low_confidence());
  const std::string text = format_report(r);
  CHECK(text.find("caveat, CartPole-v1/none, CartPole-v1/fixed-k2: 3 seeds: the IQM trims "
                  "nothing (it is the mean), and the 95% CI is the min-max of the scores") !=
        std::string::npos);
  CHECK(text.find("k_min CartPole-v1: 2 (low confidence: its cells have as few as 3 seeds, fewer "
                  "than the paper's protocol of 10)") != std::string::npos);
  const json rep = json::parse(read_file(dir.str() + "/report.json"));
  CHECK(rep["k_min"]["CartPole-v1"]["low_confidence"] == true);
  CHECK(rep["table"][0]["caveat"] == few_runs_caveat(3, 0.95));
  CHECK(read_file(dir.str() + "/report.md").find("low confidence") != std::string::npos);
}

TEST_CASE("a sweep at the paper's protocol has no caveat and a k_min at full confidence") {
  TempDir dir("protocol");
  write_text(dir.str() + "/sweep.json", "{}\n");
  for (int s = 0; s < 10; ++s) {
    write_run(dir.str(), "CartPole-v1", "none", s, 490.0 + s);
    write_run(dir.str(), "CartPole-v1", "fixed-k2", s, 489.0 + s);
  }
  const Report r = write_report(dir.str(), fast_options());
  CHECK_FALSE(r.k_min[0].low_confidence());
  const std::string text = format_report(r);
  CHECK(text.find("caveat") == std::string::npos);
  CHECK(text.find("low confidence") == std::string::npos);
  CHECK(few_seeds_note(10).empty());
  // The demo's 3 seeds: why its k_min can differ from the README's 10-seed headline.
  const std::string note = few_seeds_note(3);
  CHECK(note.find("3 seeds per k; the README's headline k_min comes from 10") != std::string::npos);
  CHECK(note.find("the 95% CI is the min-max") != std::string::npos);
}

TEST_CASE("a sweep with a --grid setting reports each setting apart, with its own k_min") {
  TempDir dir("grid");
  write_text(dir.str() + "/sweep.json", "{}\n");
  // At lr=1e-4 k = 2 recovers; at lr=1e-3 only k = 4 does.
  const std::map<std::string, std::vector<double>> scores = {
      {"none+lr=1e-4", {500, 495, 498, 490}},     {"fixed-k2+lr=1e-4", {497, 499, 490, 500}},
      {"fixed-k4+lr=1e-4", {499, 500, 496, 498}}, {"none+lr=1e-3", {400, 410, 405, 395}},
      {"fixed-k2+lr=1e-3", {100, 120, 90, 110}},  {"fixed-k4+lr=1e-3", {401, 409, 404, 398}}};
  for (const auto& [variant, s] : scores)
    for (int seed = 0; seed < int(s.size()); ++seed)
      write_run(dir.str(), "CartPole-v1", variant, seed, s[seed]);
  const Report r = write_report(dir.str(), fast_options());
  REQUIRE(r.table.size() == 6);
  // Settings in the order of their values (1e-4 before 1e-3), each with its baseline first.
  CHECK(r.table[0].variant == "none+lr=1e-4");
  CHECK(r.table[0].setting == "lr=1e-4");
  CHECK(r.table[0].projection == "none");
  CHECK(r.table[1].variant == "fixed-k2+lr=1e-4");
  CHECK(r.table[1].k == 2);
  CHECK(r.table[3].setting == "lr=1e-3");
  REQUIRE(r.k_min.size() == 2);
  CHECK(r.k_min[0].setting == "lr=1e-4");
  CHECK(r.k_min[0].k_min == 2);
  CHECK(r.k_min[1].setting == "lr=1e-3");
  CHECK(r.k_min[1].k_min == 4);
  const std::string text = format_report(r);
  CHECK(text.find("setting") != std::string::npos);
  CHECK(text.find("k_min CartPole-v1+lr=1e-3: 4") != std::string::npos);
  CHECK(format_report_markdown(r).find("| CartPole-v1 | lr=1e-4 | fixed | 2 |") !=
        std::string::npos);
  const json j = json::parse(read_file(dir.str() + "/report.json"));
  CHECK(j["k_min"]["CartPole-v1+lr=1e-4"]["k_min"] == 2);
  CHECK(j["k_min"]["CartPole-v1+lr=1e-4"]["setting"] == "lr=1e-4");
  CHECK(j["table"][0]["setting"] == "lr=1e-4");
  CHECK(j["curves"][5]["setting"] == "lr=1e-3");
  // A grid-less sweep's table has no setting column.
  TempDir plain("grid_plain");
  write_sweep(plain.str());
  CHECK(format_report(write_report(plain.str(), fast_options())).find("setting") ==
        std::string::npos);
}

TEST_CASE("a report orders settings by value: numbers numerically, then words, axis by axis") {
  TempDir dir("grid_order");
  write_text(dir.str() + "/sweep.json", "{}\n");
  for (const char* setting :
       {"encoder_width=1024", "encoder_width=wide", "encoder_width=64", "encoder_width=128",
        "encoder_width=64+lr=1e-3", "encoder_width=64+lr=1e-4", "activation=tanh"})
    write_run(dir.str(), "CartPole-v1", std::string("fixed-k2+") + setting, 0, 100);
  const Report r = write_report(dir.str(), fast_options());
  std::vector<std::string> settings;
  for (const auto& row : r.table) settings.push_back(row.setting);
  CHECK(settings == std::vector<std::string>{"activation=tanh", "encoder_width=64",
                                             "encoder_width=64+lr=1e-4", "encoder_width=64+lr=1e-3",
                                             "encoder_width=128", "encoder_width=1024",
                                             "encoder_width=wide"});
}
