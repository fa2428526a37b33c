// Aggregate statistics of RL scores as rliable computes them (Agarwal et al. 2021; rliable
// metrics.py and library.py, restated in shared/REFERENCES.md section 7), and the recovery
// threshold k_min of the bottleneck sweeps.
//
// Scores are a (runs, tasks) matrix: one row per seed, one column per env (rliable's layout).
// Every estimator subtracts a reference value before summing (the first value, or the smallest),
// so a constant input gives exactly that constant back and its interval is a single point.
//
// Stratified bootstrap (rliable's StratifiedBootstrap with task_bootstrap=False): replicate b
// draws, for every cell (n, m) independently, a run u uniform in [0, runs) and sets
// X_b[n, m] = X[u, m]: each task (stratum) resamples its own runs with replacement. The interval
// is the percentile interval of the replicate statistics, at (1 - confidence)/2 and
// (1 + confidence)/2, with NumPy's default linear interpolation between order statistics.
// Randomness: each call of a bootstrap function starts its own Rng(seed, kStreamBootstrap) and
// draws the cells of a replicate in row-major order; a curve draws its evaluation points in order
// from that one stream (independent replicates per point, as rliable's 3-D bootstrap). The same
// seed therefore gives the same draws to every variant of a report, whatever else the sweep holds.
//
// Recovery (k_min): candidate k recovers the baseline when both
//   IQM_k >= IQM_base - 0.05 |IQM_base|, and
//   [low_k, high_k] intersects [low_base, high_base] (closed intervals; touching counts).
// For positive returns the first rule is "at least 95% of the baseline"; written with |IQM_base|
// it also serves negative returns (Acrobot's -100 ... -60): "at most 5% of the baseline's
// magnitude worse", where 0.95 IQM_base would instead demand beating a negative baseline.
// k_min is the smallest k that recovers; there is none when no candidate does.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "tensor/tensor.hpp"

namespace orthorl::rl {

// (runs, tasks) scores, row-major.
using Scores = MatrixRM<double>;

// rliable's defaults: 50,000 replicates, 95% intervals.
inline constexpr int kDefaultResamples = 50'000;
inline constexpr double kDefaultConfidence = 0.95;
// The bootstrap's own Rng stream, past every stream that rng.hpp names (envs use 1'000 + i,
// evaluation envs 100'000 + i).
inline constexpr uint64_t kStreamBootstrap = 900'000;
// The recovery rule's margin: 5% of the baseline's magnitude.
inline constexpr double kRecoveryMargin = 0.05;
// The paper's protocol: 10 seeds per configuration (its Section 5); a k_min from fewer is
// low-confidence.
inline constexpr int kProtocolSeeds = 10;

// A point estimate with its interval.
struct Interval {
  double point = 0;
  double low = 0;
  double high = 0;
};

// The aggregates rliable provides.
enum class Aggregate {
  kIqm,            // 25% trimmed mean over all runs x tasks
  kMean,           // mean of per-task means
  kMedian,         // median of per-task means
  kOptimalityGap,  // gamma - mean(min(scores, gamma)), gamma = 1
};

// scipy.stats.trim_mean: sort, drop floor(proportion n) values from each end, mean of the rest.
// proportion in [0, 0.5); values non-empty and finite.
double trim_mean(std::span<const double> values, double proportion);

double aggregate_iqm(const Scores& scores);
double aggregate_mean(const Scores& scores);
double aggregate_median(const Scores& scores);
double aggregate_optimality_gap(const Scores& scores, double gamma = 1.0);
double aggregate(Aggregate metric, const Scores& scores);

// P(X > Y): the mean over tasks of the Mann-Whitney U statistic of x's column against y's
// (ties count one half) divided by n_x n_y, and 0.5 for a task whose columns are identical.
// x and y have the same number of tasks; their numbers of runs may differ.
double probability_of_improvement(const Scores& x, const Scores& y);

// NumPy's np.percentile(values, q) with the default linear method, q in [0, 100]. Reorders values.
double percentile(std::span<double> values, double q);

struct BootstrapOptions {
  int resamples = kDefaultResamples;       // replicates, >= 1
  double confidence = kDefaultConfidence;  // interval size, in (0, 1)
  uint64_t seed = 0;                       // seed of Rng(seed, kStreamBootstrap)
};

// The point estimate metric(scores) and its stratified-bootstrap percentile interval.
Interval stratified_bootstrap(const Scores& scores, Aggregate metric,
                              const BootstrapOptions& options = {});

// The same at each evaluation point of a learning curve: points[t] is the (runs, tasks) matrix
// at evaluation t; every point has the same shape.
std::vector<Interval> stratified_bootstrap_curve(std::span<const Scores> points, Aggregate metric,
                                                 const BootstrapOptions& options = {});

// The lowest IQM that can still recover the baseline: IQM_base - 0.05 |IQM_base|.
double recovery_threshold(double baseline_iqm);
// Whether a candidate recovers the baseline (both rules above).
bool recovers(const Interval& baseline, const Interval& candidate);

// What an IQM with its interval over `runs` runs of one task is not, when it is not what its
// name says; empty when both mean what they say. With runs < 4 the IQM trims floor(runs / 4) = 0
// values and is the mean. The interval is the range (min to max) of the scores when a replicate
// whose IQM is the smallest score (at least runs - floor(runs / 4) of its draws are that run) is
// more likely than a tail of the interval, (1 - confidence) / 2: at 95%, for 4 runs and fewer.
std::string few_runs_caveat(int runs, double confidence);

// One bottleneck dimension's final IQM with its interval.
struct KScore {
  int k = 0;
  Interval iqm;
};
// The smallest k among candidates (in any order) that recovers the baseline; none if none does.
std::optional<int> k_min(const Interval& baseline, std::span<const KScore> candidates);

}  // namespace orthorl::rl
