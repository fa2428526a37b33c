#include "rl/core/run.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

#include "rl/core/build_info.hpp"
#include "rl/core/signals.hpp"
#include "tensor/gemm.hpp"

namespace orthorl::rl {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// The files of a run; their presence means the directory already holds one.
constexpr const char* kRunFiles[] = {"config.json", "metrics.csv", "eval_episodes.csv",
                                     "summary.json", "checkpoint/state.ckpt"};

// The first key whose value differs between a checkpoint's config and this run's, as
// "key: checkpoint V, this run W" (empty if none). A key the checkpoint does not record was
// added after the build that wrote it, which ran with the key's default.
std::string config_difference(const nlohmann::json& saved, const RunSpec& spec) {
  for (auto it = spec.config.begin(); it != spec.config.end(); ++it) {
    const bool recorded = saved.contains(it.key());
    const nlohmann::json& was = recorded ? saved.at(it.key()) : spec.defaults.value(it.key(),
                                                                                   nlohmann::json());
    if (was != it.value())
      return it.key() + ": checkpoint " + (recorded ? was.dump() : "(not recorded; default " +
                                                                       was.dump() + ")") +
             ", this run " + it.value().dump();
  }
  for (auto it = saved.begin(); it != saved.end(); ++it)
    if (!spec.config.contains(it.key()))
      return it.key() + ": checkpoint " + it.value().dump() + ", unknown to this build";
  return "";
}
}  // namespace

Run::Run(RunSpec spec, TrainOptions options)
    : spec_(std::move(spec)),
      opt_(std::move(options)),
      progress_(opt_.progress),
      writer_(opt_.out_dir),
      evaluator_(spec_.run),
      eval_interval_(std::max<int64_t>(1, spec_.run.total_timesteps / spec_.run.num_evals)),
      last_eval_return_(kNaN) {
  next_eval_ = eval_interval_;
  if (!writer_.enabled()) {
    if (opt_.resume) throw InputError("--resume needs a run directory (--out)");
    return;
  }
  fs::create_directories(opt_.out_dir + "/checkpoint");
  lock_ = std::make_unique<RunLock>(opt_.out_dir);
  const std::string dir = opt_.out_dir;
  if (opt_.resume) {
    if (!fs::exists(checkpoint_path()))
      throw InputError("--resume: no checkpoint at " + checkpoint_path() +
                       " (the run never reached its first checkpoint: start it again with "
                       "--force)");
    return;
  }
  for (const char* f : kRunFiles) {
    if (!fs::exists(dir + "/" + f)) continue;
    if (!opt_.force)
      throw InputError(dir + " already holds a run (" + f + "); pass --resume to continue it, "
                       "or --force to discard it and start over");
    fs::remove(dir + "/" + f);
  }
}

TrainResult Run::train(Agent& agent) {
  // The run's threads also share the large products of its updates (the same bytes).
  const GemmThreadsScope gemm_threads(spec_.run.threads);
  start_ = Clock::now();
  if (opt_.resume) {
    load_checkpoint(agent);
  } else {
    agent.start(spec_.seed);
    nlohmann::json config = {{"algorithm", spec_.algorithm},
                             {"seed", spec_.seed},
                             {"config", spec_.config},
                             {"build", build_info()}};
    if (!spec_.schedule.empty()) config["schedule"] = spec_.schedule;
    writer_.write_config(config);
  }
  const int64_t total = spec_.run.total_timesteps;
  while (agent.env_steps() < total) {
    if (stop_requested() || (opt_.stop_at_steps > 0 && agent.env_steps() >= opt_.stop_at_steps)) {
      save_checkpoint(agent);
      return result("interrupted", agent);
    }
    agent.iterate();
    if (agent.env_steps() >= next_eval_) {
      evaluate_and_log(agent);
      next_eval_ += eval_interval_;
      if (++evals_done_ % spec_.run.checkpoint_every_evals == 0) save_checkpoint(agent);
    }
  }
  save_checkpoint(agent);
  TrainResult r = result("finished", agent);
  writer_.write_summary(run_summary(spec_, r));
  return r;
}

// One evaluation and one metrics row: the run's columns, the agent's, the diagnostics.
void Run::evaluate_and_log(Agent& agent) {
  const Evaluation e = evaluator_.run(uint64_t(evals_done_), [&](const Tensor& obs, PolicyStep& out) {
    agent.evaluation_policy(obs, out);
  });
  if (!e.z.allFinite() || !e.h.allFinite())
    throw RunError("the run diverged: the features z and h of the evaluation at env step " +
                   std::to_string(agent.env_steps()) + " are not finite (the last good "
                   "checkpoint is kept)");
  const FeatureDiagnostics d = diagnose(e);
  double mean = 0, sq = 0;
  for (double r : e.returns) mean += r;
  mean /= double(e.returns.size());
  for (double r : e.returns) sq += (r - mean) * (r - mean);
  const int64_t steps = agent.env_steps();
  const double wall = seconds_since_start();
  MetricsRow row;
  row.set("env_steps", double(steps));
  row.set("wall_seconds", wall);
  row.set("steps_per_second", double(steps - last_row_steps_) / std::max(1e-9, wall - last_row_wall_));
  row.set("eval_return_mean", mean);
  row.set("eval_return_std", std::sqrt(sq / double(e.returns.size())));
  agent.log(row);
  row.set("effective_rank", double(d.rank.k_eff));
  row.set("normalized_effective_rank", d.rank.normalized);
  row.set("z_norm", d.z_norm);
  row.set("h_norm", d.h_norm);
  writer_.add_evaluation(row, steps, e.returns);
  last_eval_return_ = mean;
  last_row_steps_ = steps;
  last_row_wall_ = wall;
  show_progress(mean);
}

// Steps, speed since this process started, the last eval return and the time left; a plain
// line at every tenth of the evaluations.
void Run::show_progress(double last_return) {
  const double wall = seconds_since_start();
  const int64_t steps = last_row_steps_, total = spec_.run.total_timesteps;
  const double rate = double(steps - resumed_steps_) / std::max(1e-9, wall - wall_offset_);
  char text[256];
  std::snprintf(text, sizeof text,
                "%s seed %llu: %lld/%lld steps (%.0f%%), %.0f steps/s, eval return %.1f, ETA %s",
                spec_.run.env.c_str(), (unsigned long long)spec_.seed, (long long)steps,
                (long long)total, 100.0 * double(steps) / double(total), rate, last_return,
                format_duration(double(total - steps) / std::max(1e-9, rate)).c_str());
  const int64_t tenth = std::max(1, spec_.run.num_evals / 10);
  progress_.update(text, (evals_done_ + 1) % tenth == 0 || steps >= total);
  if (steps >= total) progress_.finish();
}

double Run::seconds_since_start() const {
  return wall_offset_ + std::chrono::duration<double>(Clock::now() - start_).count();
}

TrainResult Run::result(const std::string& status, const Agent& agent) const {
  TrainResult r;
  r.status = status;
  r.env_steps = agent.env_steps();
  r.final_eval_return = last_eval_return_;
  r.wall_seconds = seconds_since_start();
  r.columns = writer_.columns();
  r.metrics = writer_.rows();
  return r;
}

void Run::archive_counters(Archive& ar) {
  double wall = seconds_since_start();
  ar("next_eval", next_eval_)("evals_done", evals_done_)("last_eval_return", last_eval_return_);
  ar("last_row_steps", last_row_steps_)("last_row_wall", last_row_wall_)("wall", wall);
  ar("writer", writer_);
  if (ar.reading()) wall_offset_ = wall;
}

// Everything the rest of the run depends on, in one atomically written file.
void Run::save_checkpoint(Agent& agent) {
  if (!writer_.enabled()) return;
  Archive ar = Archive::writer();
  ar("config", spec_.config.dump())("seed", spec_.seed);
  archive_counters(ar);
  ar("agent", agent);
  ar.save(checkpoint_path());
}

int64_t Run::restore(Agent& agent) {
  load_checkpoint(agent);
  return evals_done_;
}

void Run::load_checkpoint(Agent& agent) {
  Archive ar = Archive::load(checkpoint_path());
  std::string config;
  uint64_t seed = 0;
  ar("config", config)("seed", seed);
  const nlohmann::json saved = nlohmann::json::parse(config, nullptr, /*allow_exceptions=*/false);
  if (!saved.is_object())
    throw RunError("the checkpoint in " + opt_.out_dir + " records a config that is not a JSON "
                   "object; the file is damaged");
  std::string difference = config_difference(saved, spec_);
  if (difference.empty() && seed != spec_.seed)
    difference = "seed: checkpoint " + std::to_string(seed) + ", this run " +
                 std::to_string(spec_.seed);
  if (!difference.empty())
    throw InputError("the checkpoint in " + opt_.out_dir + " was written by a different config "
                     "or seed (" + difference + "); refusing to resume (rerun with the flags "
                     "that started it, or start a fresh run directory)");
  archive_counters(ar);
  ar("agent", agent);
  ar.expect_end();
  resumed_steps_ = agent.env_steps();
}

SavedAgent restore_agent(RunSpec spec, std::unique_ptr<Agent> agent, const std::string& run_dir) {
  const std::string checkpoint = run_dir + "/checkpoint/state.ckpt";
  if (!fs::exists(checkpoint))
    throw InputError(run_dir + " holds no checkpoint (" + checkpoint + "): the run never "
                     "reached its first one; train it further with --resume");
  SavedAgent saved{run_dir, std::move(spec), std::move(agent), 0};
  Run run(saved.spec, TrainOptions{run_dir, /*resume=*/true});
  saved.evals_done = run.restore(*saved.agent);
  return saved;
}

nlohmann::json evaluate_saved(SavedAgent& saved, const EvalRequest& request) {
  if (request.episodes < 0 || request.episodes > 100'000)
    throw InputError("--episodes " + std::to_string(request.episodes) +
                     "; accepted: an integer in [1, 100000]");
  const RunSpec& spec = saved.spec;
  Agent& agent = *saved.agent;
  // The episodes of the run's last evaluation, unless asked otherwise.
  const uint64_t seed =
      request.seed.value_or(kEvalSeed + uint64_t(std::max<int64_t>(0, saved.evals_done - 1)));
  RunConfig config = spec.run;
  if (request.episodes > 0) config.test_envs = request.episodes;
  Evaluator evaluator(config);
  const Evaluation e = evaluator.run_seeded(seed, [&](const Tensor& obs, PolicyStep& out) {
    agent.evaluation_policy(obs, out);
  });
  // The same figures as a metrics row, and every episode.
  double mean = 0, sq = 0;
  for (double r : e.returns) mean += r;
  mean /= double(e.returns.size());
  for (double r : e.returns) sq += (r - mean) * (r - mean);
  const FeatureDiagnostics d = diagnose(e);
  const std::string projection = nn::to_string(spec.network.projection);
  return {{"run", saved.run_dir},
          {"algorithm", spec.algorithm},
          {"env", spec.run.env},
          {"variant", variant_name(projection, spec.network.bottleneck_width())},
          {"seed", spec.seed},
          {"env_steps", agent.env_steps()},
          {"eval_seed", seed},
          {"episodes", e.returns.size()},
          {"return_mean", mean},
          {"return_std", std::sqrt(sq / double(e.returns.size()))},
          {"return_min", *std::min_element(e.returns.begin(), e.returns.end())},
          {"return_max", *std::max_element(e.returns.begin(), e.returns.end())},
          {"returns", e.returns},
          {"lengths", e.lengths},
          {"effective_rank", d.rank.k_eff},
          {"normalized_effective_rank", d.rank.normalized},
          {"z_norm", d.z_norm},
          {"h_norm", d.h_norm}};
}

nlohmann::json run_summary(const RunSpec& spec, const TrainResult& r) {
  auto column = [&](const char* name) {
    for (size_t c = 0; c < r.columns.size(); ++c)
      if (r.columns[c] == name) return r.metrics.back()[c];
    return kNaN;
  };
  const std::string projection = nn::to_string(spec.network.projection);
  return {{"algorithm", spec.algorithm},
          {"env", spec.run.env},
          {"variant", variant_name(projection, spec.network.bottleneck_width())},
          {"projection", projection},
          {"k", spec.network.bottleneck_width()},
          {"seed", spec.seed},
          {"status", r.status},
          {"env_steps", r.env_steps},
          {"wall_seconds", r.wall_seconds},
          {"final_eval_return", r.final_eval_return},
          {"final_normalized_effective_rank", column("normalized_effective_rank")},
          {"final_h_norm", column("h_norm")}};
}

}  // namespace orthorl::rl
