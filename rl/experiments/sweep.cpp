#include "rl/experiments/sweep.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "nn/ortho_projection.hpp"
#include "rl/core/run_layout.hpp"
#include "rl/core/run_lock.hpp"
#include "rl/core/signals.hpp"
#include "rl/experiments/presets.hpp"
#include "tensor/atomic_file.hpp"

extern char** environ;

namespace orthorl::rl {

namespace fs = std::filesystem;

GridAxis parse_grid_axis(const std::string& text) {
  const size_t eq = text.find('=');
  GridAxis axis;
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size())
    throw InputError("sweep: --grid '" + text +
                     "' is not accepted; accepted: key=v1,v2,... "
                     "(e.g. --grid lr=1e-4,2.5e-4)");
  axis.key = text.substr(0, eq);
  std::stringstream values(text.substr(eq + 1));
  for (std::string v; std::getline(values, v, ',');) {
    if (v.empty() || v.find('/') != std::string::npos)
      throw InputError("sweep: --grid " + axis.key + " has the value '" + v +
                       "'; accepted: "
                       "non-empty values without '/', separated by commas");
    if (std::find(axis.values.begin(), axis.values.end(), v) != axis.values.end())
      throw InputError("sweep: --grid " + axis.key + " lists '" + v + "' twice");
    axis.values.push_back(v);
  }
  return axis;
}

namespace {

// The keys a sweep sets itself, and the option that sweeps each.
const std::map<std::string, std::string>& own_keys() {
  static const std::map<std::string, std::string> keys = {{"k", "--k"},
                                                          {"projection", "--projection"},
                                                          {"projection_init", "--init"},
                                                          {"seed", "--seeds"},
                                                          {"total_timesteps", "--steps"},
                                                          {"env", "--preset a,b or --set env=..."}};
  return keys;
}

// Every combination of the grid's values, in order (the last axis fastest): each as its
// setting ("key=value[+key=value...]") and its overrides. One empty setting without a grid.
std::vector<std::pair<std::string, std::vector<std::string>>> grid_settings(const SweepSpec& spec) {
  std::vector<std::pair<std::string, std::vector<std::string>>> out = {{"", {}}};
  for (const GridAxis& axis : spec.grid) {
    if (const auto it = own_keys().find(axis.key); it != own_keys().end())
      throw InputError("sweep: --grid " + axis.key + " is not accepted: the sweep sets " +
                       axis.key + " itself; use " + it->second);
    for (const std::string& o : spec.overrides)
      if (o.rfind(axis.key + "=", 0) == 0)
        throw InputError("sweep: " + axis.key + " is both in --grid and in --set " + o +
                         "; give it once");
    for (const GridAxis& other : spec.grid)
      if (&other != &axis && other.key == axis.key)
        throw InputError("sweep: --grid " + axis.key + " is given twice; give one list");
    std::vector<std::pair<std::string, std::vector<std::string>>> grown;
    for (const auto& [setting, overrides] : out)
      for (const std::string& v : axis.values) {
        const std::string kv = axis.key + "=" + v;
        std::vector<std::string> o = overrides;
        o.push_back(kv);
        grown.push_back({setting.empty() ? kv : setting + "+" + kv, o});
      }
    out = std::move(grown);
  }
  return out;
}

// One --k entry: 0 for the baseline ("none"), else an integer >= 1.
int parse_k(const std::string& ks) {
  if (ks == "none") return 0;
  size_t used = 0;
  int k = 0;
  try {
    k = std::stoi(ks, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != ks.size() || k < 1)
    throw InputError("sweep: k '" + ks + "' is not accepted; accepted: none or an integer >= 1");
  return k;
}

// Resolves and validates one cell (its preset, setting, projection and k set), then appends a
// run per seed.
void plan_cell(const SweepSpec& spec, SweepRun r, const std::vector<std::string>& setting,
               std::vector<SweepRun>& runs) {
  r.variant = variant_name(r.projection, r.k, r.setting);
  std::vector<std::string> sets = spec.overrides;
  sets.insert(sets.end(), setting.begin(), setting.end());
  ConfigRequest request{
      r.preset, "", {"projection=" + r.projection, "projection_init=" + r.projection_init}};
  if (r.projection != "none") request.overrides.push_back("k=" + std::to_string(r.k));
  if (spec.steps > 0) request.overrides.push_back("total_timesteps=" + std::to_string(spec.steps));
  request.overrides.insert(request.overrides.end(), sets.begin(), sets.end());
  ResolvedConfig cell;
  try {
    cell = resolve_config(request);
  } catch (const InputError& e) {
    throw InputError("sweep: the cell " + r.env + "/" + r.variant +
                     " is not a valid run: " + e.what());
  }
  r.env = cell.config.at("env").get<std::string>();  // --set env=... included
  // A cell that can never learn: refused under --strict, else warned about once.
  for (const std::string& w : find_agent(cell.agent).warnings(cell.config)) {
    const std::string what = "the cell " + r.env + "/" + r.variant + ": " + w;
    if (spec.strict) throw InputError("sweep --strict: " + what);
    r.warnings.push_back(what);
  }
  for (int seed = 0; seed < spec.seeds; ++seed) {
    SweepRun s = r;
    s.seed = seed;
    s.dir = run_dir(spec.out, s.env, s.variant, seed);
    s.argv = {"train",  "--preset",        s.preset, "--projection",       s.projection,
              "--init", s.projection_init, "--seed", std::to_string(seed), "--out",
              s.dir};
    if (s.projection != "none") s.argv.insert(s.argv.end(), {"--k", std::to_string(s.k)});
    if (spec.steps > 0) s.argv.insert(s.argv.end(), {"--steps", std::to_string(spec.steps)});
    for (const auto& o : sets) s.argv.insert(s.argv.end(), {"--set", o});
    runs.push_back(s);
  }
}

}  // namespace

std::vector<SweepRun> plan_sweep(const SweepSpec& spec) {
  if (spec.presets.empty()) throw InputError("sweep: no preset given");
  if (spec.ks.empty()) throw InputError("sweep: no k given (e.g. --k none,1,2)");
  if (spec.projections.empty())
    throw InputError("sweep: no projection mode given (e.g. --projection fixed,gaussian)");
  if (spec.seeds < 1)
    throw InputError("sweep: --seeds must be >= 1, got " + std::to_string(spec.seeds));
  if (spec.steps < 0)
    throw InputError("sweep: --steps must be >= 1, got " + std::to_string(spec.steps));
  for (const std::string& projection : spec.projections)
    if (projection == "none")
      throw InputError(
          "sweep: --projection none is not a bottlenecked mode (the baseline is "
          "--k none); accepted: fixed, trainable, gaussian");
  if (spec.projection_inits.empty())
    throw InputError("sweep: no --init given; accepted: a comma list of qr, svd, polar");
  for (size_t i = 0; i < spec.projection_inits.size(); ++i) {
    const std::string& init = spec.projection_inits[i];
    try {
      nn::parse_projection_init(init);
    } catch (const InputError& e) {
      throw InputError(std::string("sweep: --init: ") + e.what());
    }
    if (std::find(spec.projection_inits.begin(), spec.projection_inits.begin() + i, init) !=
        spec.projection_inits.begin() + i)
      throw InputError("sweep: --init lists '" + init + "' twice");
  }
  const bool draws_b = std::any_of(spec.projections.begin(), spec.projections.end(),
                                   [](const std::string& p) { return p != "gaussian"; });
  if (!draws_b && spec.projection_inits != std::vector<std::string>{"qr"})
    throw InputError(
        "sweep: --init has no effect with --projection gaussian (only fixed and trainable draw "
        "an orthonormal B); leave it at qr");
  const auto settings = grid_settings(spec);
  std::vector<SweepRun> runs;
  for (const std::string& preset : spec.presets) {
    SweepRun cell;
    cell.preset = preset;
    cell.env = find_preset(preset).config.at("env").get<std::string>();
    for (const auto& [setting, setting_overrides] : settings) {
      cell.setting = setting;
      for (const std::string& ks : spec.ks) {
        // One cell per k and projection mode; the baseline is one cell whatever the modes.
        cell.k = parse_k(ks);
        if (cell.k == 0) {
          cell.projection = "none";
          plan_cell(spec, cell, setting_overrides, runs);
          continue;
        }
        for (const std::string& projection : spec.projections) {
          cell.projection = projection;
          if (projection == "gaussian") {
            plan_cell(spec, cell, setting_overrides, runs);
            continue;
          }
          for (const std::string& init : spec.projection_inits) {
            SweepRun drawn = cell;
            drawn.projection_init = init;
            if (init != "qr")
              drawn.setting += (setting.empty() ? "" : "+") + ("projection_init=" + init);
            plan_cell(spec, drawn, setting_overrides, runs);
          }
        }
      }
    }
  }
  return runs;
}

namespace {

// One mode or init as a string (as sweep.json has always recorded it), several as a list.
nlohmann::json projections_json(const std::vector<std::string>& modes) {
  return modes.size() == 1 ? nlohmann::json(modes[0]) : nlohmann::json(modes);
}

nlohmann::json spec_json(const SweepSpec& s) {
  std::string agents;
  for (const auto& p : s.presets) {
    const std::string& a = find_preset(p).agent;
    if (agents.find(a) == std::string::npos) agents += (agents.empty() ? "" : ",") + a;
  }
  nlohmann::json out = {{"algorithm", agents},
                        {"presets", s.presets},
                        {"ks", s.ks},
                        {"seeds", s.seeds},
                        {"projection", projections_json(s.projections)},
                        {"projection_init", projections_json(s.projection_inits)},
                        {"overrides", s.overrides},
                        {"steps", s.steps}};
  // Only a sweep with a grid records one, so that a grid-less sweep.json stays as it was.
  if (!s.grid.empty()) {
    out["grid"] = nlohmann::json::array();
    for (const GridAxis& a : s.grid) out["grid"].push_back({{"key", a.key}, {"values", a.values}});
  }
  return out;
}

bool finished(const SweepRun& r) { return fs::exists(r.dir + "/summary.json"); }

// Seed-major order: every (env, variant) cell gets seed 0 before any gets seed 1, so that a
// sweep (or an array) stopped early still covers the whole grid.
std::vector<const SweepRun*> seed_major(const std::vector<SweepRun>& runs) {
  std::vector<const SweepRun*> order;
  for (const auto& r : runs) order.push_back(&r);
  std::stable_sort(order.begin(), order.end(),
                   [](const SweepRun* a, const SweepRun* b) { return a->seed < b->seed; });
  return order;
}

// The warnings of each cell, once (on its seed 0).
void warn_cells(const std::vector<SweepRun>& runs) {
  for (const SweepRun& r : runs)
    if (r.seed == 0)
      for (const std::string& w : r.warnings)
        std::fprintf(stderr, "orthorl: warning: %s\n", w.c_str());
}

// Starts `exe argv...` with OMP_NUM_THREADS=1 and stdout/stderr into <dir>/log.txt.
pid_t spawn_run(const std::string& exe, const SweepRun& r) {
  fs::create_directories(r.dir);
  std::vector<std::string> args = {exe};
  args.insert(args.end(), r.argv.begin(), r.argv.end());
  // Continue a run that checkpointed; restart one that stopped before its first checkpoint.
  if (fs::exists(r.dir + "/checkpoint/state.ckpt")) {
    args.push_back("--resume");
  } else if (fs::exists(r.dir + "/config.json")) {
    args.push_back("--force");
  }
  std::vector<char*> cargs;
  for (auto& a : args) cargs.push_back(a.data());
  cargs.push_back(nullptr);
  std::vector<std::string> env_strings;
  for (char** e = environ; *e; ++e)
    if (std::string(*e).rfind("OMP_NUM_THREADS=", 0) != 0) env_strings.push_back(*e);
  env_strings.push_back("OMP_NUM_THREADS=1");
  std::vector<char*> cenv;
  for (auto& e : env_strings) cenv.push_back(e.data());
  cenv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  const std::string log = r.dir + "/log.txt";
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, exe.c_str(), &fa, nullptr, cargs.data(), cenv.data());
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) throw RunError("sweep: cannot start " + exe + ": " + std::strerror(rc));
  return pid;
}

}  // namespace

namespace {
// Whether grid `mine` is grid `theirs` grown: as many seeds or more, every k of theirs among
// its k, and everything else the same.
bool grows(const nlohmann::json& theirs, const nlohmann::json& mine) {
  nlohmann::json rest_theirs = theirs, rest_mine = mine;
  for (nlohmann::json* j : {&rest_theirs, &rest_mine}) {
    j->erase("ks");
    j->erase("seeds");
  }
  if (rest_theirs != rest_mine || !theirs.contains("ks") || !theirs.contains("seeds") ||
      mine.at("seeds").get<int>() < theirs.at("seeds").get<int>())
    return false;
  for (const auto& k : theirs.at("ks"))
    if (std::find(mine.at("ks").begin(), mine.at("ks").end(), k) == mine.at("ks").end())
      return false;
  return true;
}
}  // namespace

void claim_sweep_dir(const SweepSpec& spec) {
  const std::string path = spec.out + "/sweep.json";
  const nlohmann::json mine = spec_json(spec);
  if (fs::exists(path)) {
    const auto theirs = nlohmann::json::parse(read_file(path));
    if (theirs == mine) return;
    if (!grows(theirs, mine))
      throw InputError("sweep: " + spec.out + " holds a sweep with a different grid or config (" +
                       theirs.dump() +
                       "); a sweep may only grow, by more seeds or more k with "
                       "the rest unchanged; refusing to mix runs: use another --out");
  }
  fs::create_directories(spec.out);
  atomic_write_file(path, mine.dump(2) + "\n");
}

namespace {

// "sweep DIR: 5/12 done (2 already), 2 running, 1 failed, 1m05s, ETA 2m10s; <event>"
std::string sweep_progress_text(const SweepSpec& spec, const SweepReport& rep, size_t running,
                                double seconds, const std::string& event) {
  const int done = rep.skipped + rep.finished;
  const int left = rep.total - done - int(rep.failed.size() + rep.elsewhere.size());
  std::string s =
      "sweep " + spec.out + ": " + std::to_string(done) + "/" + std::to_string(rep.total) + " done";
  if (rep.skipped > 0) s += " (" + std::to_string(rep.skipped) + " already)";
  s += ", " + std::to_string(running) + " running";
  if (!rep.failed.empty()) s += ", " + std::to_string(rep.failed.size()) + " failed";
  s += ", " + format_duration(seconds);
  if (rep.finished > 0 && left > 0)
    s += ", ETA " + format_duration(double(left) * seconds / double(rep.finished));
  return event.empty() ? s : s + "; " + event;
}

}  // namespace

SweepReport run_sweep(const SweepSpec& spec, int jobs, const std::string& exe,
                      ProgressMode progress_mode) {
  if (jobs < 1) throw InputError("sweep: --jobs must be >= 1, got " + std::to_string(jobs));
  const auto runs = plan_sweep(spec);
  warn_cells(runs);
  claim_sweep_dir(spec);
  install_stop_handlers();
  SweepReport rep;
  rep.total = int(runs.size());
  const std::vector<const SweepRun*> order = seed_major(runs);
  std::map<pid_t, const SweepRun*> running;
  size_t next = 0;
  Progress progress(progress_mode);
  const auto start = std::chrono::steady_clock::now();
  auto show = [&](const std::string& event, bool milestone) {
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    progress.update(sweep_progress_text(spec, rep, running.size(), seconds, event), milestone);
  };
  // Keep `jobs` children running; reap in completion order.
  while (next < order.size() || !running.empty()) {
    while (!stop_requested() && next < order.size() && int(running.size()) < jobs) {
      const SweepRun& r = *order[next++];
      if (finished(r)) {
        ++rep.skipped;
        continue;
      }
      if (RunLock::held_elsewhere(r.dir)) {
        rep.elsewhere.push_back(r.dir);
        continue;
      }
      running[spawn_run(exe, r)] = &r;
      show("started " + r.env + "/" + r.variant + "/seed" + std::to_string(r.seed), false);
    }
    if (running.empty()) break;
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR) {
        // Forward a stop request to the children: they checkpoint and exit.
        for (auto& [child, run] : running) ::kill(child, SIGTERM);
        continue;
      }
      break;
    }
    auto it = running.find(pid);
    if (it == running.end()) continue;
    const SweepRun& r = *it->second;
    std::string event = r.env + "/" + r.variant + "/seed" + std::to_string(r.seed);
    if (WIFEXITED(status) && WEXITSTATUS(status) == 0 && finished(r)) {
      ++rep.finished;
      event = "finished " + event;
    } else if (RunLock::held_elsewhere(r.dir)) {
      // Another process took the run between the check and the child's start.
      rep.elsewhere.push_back(r.dir);
      event = "running elsewhere: " + event;
    } else if (!stop_requested()) {
      rep.failed.push_back(r.dir);
      event = "failed " + event;
    } else {
      event = "stopped " + event;
    }
    running.erase(it);
    show(event, true);
  }
  rep.interrupted = stop_requested();
  return rep;
}

namespace {

// s in POSIX shell single quotes: 'it'\''s'.
std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// A path in an sbatch filename pattern, where % starts a pattern and %% is a literal %.
std::string slurm_pattern_escape(const std::string& s) {
  std::string e;
  for (char c : s) e += c == '%' ? std::string("%%") : std::string(1, c);
  return e;
}

}  // namespace

std::string emit_slurm(const SweepSpec& given, const std::string& exe) {
  // A task runs in whatever directory the job was submitted from: every path is absolute.
  SweepSpec spec = given;
  spec.out = fs::absolute(given.out).lexically_normal().string();
  while (spec.out.size() > 1 && spec.out.back() == '/') spec.out.pop_back();
  // The task script finds a run's directory after '--out' in its quoted command line.
  if (spec.out.find_first_of("'\n\"") != std::string::npos)
    throw InputError("sweep --emit-slurm: the sweep directory '" + spec.out + "' holds a quote or "
                     "a newline; accepted: a path without ', \" or newlines");
  const auto runs = plan_sweep(spec);
  warn_cells(runs);
  claim_sweep_dir(spec);
  std::string tasks;
  for (const SweepRun* r : seed_major(runs)) {
    std::string line = shell_quote(exe);
    for (const auto& a : r->argv) line += " " + shell_quote(a);
    tasks += line + "\n";
  }
  const std::string tasks_path = spec.out + "/tasks.txt";
  atomic_write_file(tasks_path, tasks);
  const std::string n = std::to_string(runs.size()), path = spec.out + "/sweep.sbatch";
  const std::string script =
      "#!/bin/bash\n"
      "# One array task per run directory: task i runs line i + 1 of tasks.txt (seed-major, as a\n"
      "# local sweep runs them, so that the first tasks to run cover the grid). A finished run\n"
      "# exits 0 at once, an interrupted one resumes from its checkpoint. USR1 (120 s before the\n"
      "# time limit, or scancel --batch --signal=USR1) or TERM makes the run write a checkpoint\n"
      "# and exit 3, so the task ends FAILED with exit code 3: scontrol requeue it, or submit\n"
      "# this script again, and it continues. Options given to sbatch override these.\n"
      "#SBATCH --job-name=orthorl-sweep\n"
      "#SBATCH --array=0-" +
      std::to_string(runs.size() - 1) +
      "\n"
      "#SBATCH --cpus-per-task=1\n"
      "#SBATCH --signal=B:USR1@120\n"
      "#SBATCH --requeue\n"
      "#SBATCH --open-mode=append\n"
      "#SBATCH --output=\"" + slurm_pattern_escape(spec.out) + "/slurm-%A_%a.out\"\n"
      "export OMP_NUM_THREADS=1\n"
      "script=" + shell_quote(path) + " tasks=" + shell_quote(tasks_path) + "\n"
      "if [ -z \"${SLURM_ARRAY_TASK_ID:-}\" ]; then\n"
      "  echo \"$script: not a Slurm array task (submit it with: sbatch '$script')\" >&2; exit 2\n"
      "fi\n"
      "line=$(sed -n \"$((SLURM_ARRAY_TASK_ID + 1))p\" \"$tasks\")\n"
      "if [ -z \"$line\" ]; then\n"
      "  echo \"$script: array task $SLURM_ARRAY_TASK_ID has no line in $tasks; accepted: 0 to " +
      std::to_string(runs.size() - 1) + " (" + n + " runs)\" >&2; exit 2\n"
      "fi\n"
      "dir=$(echo \"$line\" | sed -E \"s/.*'--out' '([^']*)'.*/\\1/\")\n"
      "[ -f \"$dir/summary.json\" ] && exit 0\n"
      "resume=\"\"; [ -f \"$dir/checkpoint/state.ckpt\" ] && resume=--resume\n"
      "eval \"exec $line $resume\"\n";
  atomic_write_file(path, script);
  return path;
}

}  // namespace orthorl::rl
