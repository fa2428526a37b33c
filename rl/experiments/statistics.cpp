#include "rl/experiments/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <string>

#include "tensor/rng.hpp"

namespace orthorl::rl {

namespace {

std::string shape_str(const Scores& s) {
  return "(" + std::to_string(s.rows()) + "," + std::to_string(s.cols()) + ")";
}

// Scores are non-empty and finite: a NaN return is a failed run, never a number to average.
void check_scores(const Scores& s, const std::string& what) {
  ORTHORL_CHECK(s.rows() > 0 && s.cols() > 0, what + ": scores " + shape_str(s) +
                                                  " are empty; expected at least one run and "
                                                  "one task");
  for (Eigen::Index r = 0; r < s.rows(); ++r)
    for (Eigen::Index m = 0; m < s.cols(); ++m)
      ORTHORL_CHECK(std::isfinite(s(r, m)),
                    what + ": score of run " + std::to_string(r) + " on task " + std::to_string(m) +
                        " is " + std::to_string(s(r, m)) + "; expected finite scores");
}

void check_options(const BootstrapOptions& o) {
  ORTHORL_CHECK(o.resamples >= 1,
                "bootstrap: resamples = " + std::to_string(o.resamples) + "; expected at least 1");
  ORTHORL_CHECK(
      o.confidence > 0 && o.confidence < 1,
      "bootstrap: confidence = " + std::to_string(o.confidence) + "; expected a value in (0, 1)");
}

// Number of values trimmed from each end: floor(proportion n), as scipy's int(proportion * n).
int64_t trim_count(int64_t n, double proportion) { return int64_t(proportion * double(n)); }

// Everything one metric needs, computed once, so that a replicate allocates nothing.
// IQM: the pooled values sorted once; a resample is a count per sorted slot, and the trimmed
// mean walks the slots in order (an O(n) counting sort, no comparisons per replicate).
// The others: per-task sums of (value - reference).
class Replicator {
 public:
  Replicator(const Scores& scores, Aggregate metric)
      : metric_(metric), runs_(int(scores.rows())), tasks_(int(scores.cols())) {
    const int n = runs_ * tasks_;
    values_ = scores;
    if (metric_ == Aggregate::kOptimalityGap) values_ = values_.cwiseMin(kGamma);
    reference_ = values_(0, 0);
    task_sum_.assign(tasks_, 0);
    if (metric_ != Aggregate::kIqm) return;
    // Sort the pooled cells; slot_(r, m) is the sorted position of cell (r, m).
    std::vector<int> order(n);
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return values_.data()[a] < values_.data()[b]; });
    sorted_.resize(n);
    slot_.resize(n);
    for (int i = 0; i < n; ++i) {
      sorted_[i] = values_.data()[order[i]];
      slot_[order[i]] = i;
    }
    reference_ = sorted_[0];
    counts_.assign(n, 0);
    cut_ = trim_count(n, 0.25);
  }

  double point() {
    return evaluate([](int r, int) { return r; });
  }
  double replicate(Rng& rng) {
    return evaluate([&](int, int) { return int(rng.integer(uint64_t(runs_))); });
  }

 private:
  static constexpr double kGamma = 1.0;  // rliable's optimality-gap threshold

  // The metric of the resample X_b[r, m] = X[draw(r, m), m], cells drawn in row-major order.
  template <typename Draw>
  double evaluate(Draw draw) {
    const int n = runs_ * tasks_;
    if (metric_ == Aggregate::kIqm) {
      std::fill(counts_.begin(), counts_.end(), 0);
      for (int r = 0; r < runs_; ++r)
        for (int m = 0; m < tasks_; ++m) ++counts_[slot_[draw(r, m) * tasks_ + m]];
      // Sum the sorted positions [cut, n - cut) slot by slot.
      double sum = 0;
      int64_t pos = 0;
      for (int i = 0; i < n && pos < n - cut_; ++i) {
        // Branch-free: the counts are random, so a branch on them would mispredict.
        const int64_t c = counts_[i];
        const int64_t kept =
            std::max<int64_t>(0, std::min(pos + c, n - cut_) - std::max(pos, cut_));
        sum += double(kept) * (sorted_[i] - reference_);
        pos += c;
      }
      return reference_ + sum / double(n - 2 * cut_);
    }
    std::fill(task_sum_.begin(), task_sum_.end(), 0.0);
    for (int r = 0; r < runs_; ++r)
      for (int m = 0; m < tasks_; ++m) task_sum_[m] += values_(draw(r, m), m) - reference_;
    if (metric_ == Aggregate::kMedian) {
      // Median of per-task means; an even count takes the mean of the two middle ones (NumPy).
      for (double& s : task_sum_) s = reference_ + s / runs_;
      const int mid = tasks_ / 2;
      std::nth_element(task_sum_.begin(), task_sum_.begin() + mid, task_sum_.end());
      const double upper = task_sum_[mid];
      if (tasks_ % 2 == 1) return upper;
      const double lower = *std::max_element(task_sum_.begin(), task_sum_.begin() + mid);
      return (lower + upper) / 2;
    }
    // Equal runs per task: the mean of per-task means is the mean of all cells.
    const double mean =
        reference_ + std::accumulate(task_sum_.begin(), task_sum_.end(), 0.0) / double(n);
    return metric_ == Aggregate::kMean ? mean : kGamma - mean;
  }

  Aggregate metric_;
  int runs_, tasks_;
  Scores values_;                 // (runs, tasks), clipped at gamma for the optimality gap
  double reference_ = 0;          // subtracted before summing
  std::vector<double> task_sum_;  // (tasks)
  std::vector<double> sorted_;    // (runs * tasks) pooled values, ascending (IQM)
  std::vector<int> slot_;         // (runs * tasks) sorted position of cell r * tasks + m (IQM)
  std::vector<int64_t> counts_;   // (runs * tasks) draws per sorted slot (IQM)
  int64_t cut_ = 0;               // values trimmed from each end (IQM)
};

// Fill stats with replicates and return the point estimate with its percentile interval.
Interval bootstrap_interval(Replicator& rep, Rng& rng, std::vector<double>& stats,
                            double confidence) {
  for (double& s : stats) s = rep.replicate(rng);
  const double alpha = (1 - confidence) / 2;
  Interval out;
  out.point = rep.point();
  out.low = percentile(stats, 100 * alpha);
  out.high = percentile(stats, 100 * (1 - alpha));
  return out;
}

}  // namespace

double trim_mean(std::span<const double> values, double proportion) {
  ORTHORL_CHECK(!values.empty(), "trim_mean: no values; expected at least one");
  ORTHORL_CHECK(
      proportion >= 0 && proportion < 0.5,
      "trim_mean: proportion = " + std::to_string(proportion) + "; expected a value in [0, 0.5)");
  std::vector<double> v(values.begin(), values.end());
  for (double x : v)
    ORTHORL_CHECK(std::isfinite(x),
                  "trim_mean: value " + std::to_string(x) + "; expected finite values");
  std::sort(v.begin(), v.end());
  const int64_t n = int64_t(v.size());
  const int64_t cut = trim_count(n, proportion);
  // Mean of the kept values, relative to the smallest kept one.
  double sum = 0;
  for (int64_t i = cut; i < n - cut; ++i) sum += v[i] - v[cut];
  return v[cut] + sum / double(n - 2 * cut);
}

double aggregate(Aggregate metric, const Scores& scores) {
  check_scores(scores, "aggregate");
  return Replicator(scores, metric).point();
}

double aggregate_iqm(const Scores& scores) { return aggregate(Aggregate::kIqm, scores); }
double aggregate_mean(const Scores& scores) { return aggregate(Aggregate::kMean, scores); }
double aggregate_median(const Scores& scores) { return aggregate(Aggregate::kMedian, scores); }

double aggregate_optimality_gap(const Scores& scores, double gamma) {
  check_scores(scores, "aggregate_optimality_gap");
  // gamma - mean(min(scores, gamma)), relative to the first clipped value.
  const double ref = std::min(scores(0, 0), gamma);
  double sum = 0;
  for (Eigen::Index i = 0; i < scores.size(); ++i) sum += std::min(scores.data()[i], gamma) - ref;
  return gamma - (ref + sum / double(scores.size()));
}

double probability_of_improvement(const Scores& x, const Scores& y) {
  check_scores(x, "probability_of_improvement");
  check_scores(y, "probability_of_improvement");
  ORTHORL_CHECK(x.cols() == y.cols(), "probability_of_improvement: x " + shape_str(x) + " and y " +
                                          shape_str(y) + " have different numbers of tasks");
  double total = 0;
  for (Eigen::Index m = 0; m < x.cols(); ++m) {
    // Identical columns: 0.5 by rliable's convention.
    if (x.rows() == y.rows() && x.col(m) == y.col(m)) {
      total += 0.5;
      continue;
    }
    // Mann-Whitney U of x against y (alternative "greater"): wins plus half the ties.
    double u = 0;
    for (Eigen::Index i = 0; i < x.rows(); ++i)
      for (Eigen::Index j = 0; j < y.rows(); ++j)
        u += x(i, m) > y(j, m) ? 1.0 : x(i, m) == y(j, m) ? 0.5 : 0.0;
    total += u / double(x.rows() * y.rows());
  }
  return total / double(x.cols());
}

double percentile(std::span<double> values, double q) {
  ORTHORL_CHECK(!values.empty(), "percentile: no values; expected at least one");
  ORTHORL_CHECK(q >= 0 && q <= 100,
                "percentile: q = " + std::to_string(q) + "; expected a value in [0, 100]");
  // Virtual index (n - 1) q / 100 between the order statistics below and above it.
  const size_t n = values.size();
  const double h = double(n - 1) * (q / 100);
  const size_t below = std::min(size_t(std::floor(h)), n - 1);
  std::nth_element(values.begin(), values.begin() + below, values.end());
  const double a = values[below];
  if (below + 1 >= n) return a;
  const double b = *std::min_element(values.begin() + below + 1, values.end());
  // NumPy's _lerp: from the nearer end, so t = 1 gives b exactly.
  const double t = h - double(below);
  const double diff = b - a;
  return t >= 0.5 ? b - diff * (1 - t) : a + diff * t;
}

Interval stratified_bootstrap(const Scores& scores, Aggregate metric,
                              const BootstrapOptions& options) {
  check_scores(scores, "stratified_bootstrap");
  check_options(options);
  Replicator rep(scores, metric);
  Rng rng(options.seed, kStreamBootstrap);
  std::vector<double> stats(options.resamples);
  return bootstrap_interval(rep, rng, stats, options.confidence);
}

std::vector<Interval> stratified_bootstrap_curve(std::span<const Scores> points, Aggregate metric,
                                                 const BootstrapOptions& options) {
  check_options(options);
  ORTHORL_CHECK(!points.empty(),
                "stratified_bootstrap_curve: no evaluation points; expected at "
                "least one");
  for (size_t t = 0; t < points.size(); ++t) {
    ORTHORL_CHECK(points[t].rows() == points[0].rows() && points[t].cols() == points[0].cols(),
                  "stratified_bootstrap_curve: point " + std::to_string(t) + " has scores " +
                      shape_str(points[t]) + "; expected " + shape_str(points[0]) +
                      " like point 0");
    check_scores(points[t], "stratified_bootstrap_curve: point " + std::to_string(t));
  }
  // One stream for the whole curve, drawn point after point.
  Rng rng(options.seed, kStreamBootstrap);
  std::vector<double> stats(options.resamples);
  std::vector<Interval> out;
  out.reserve(points.size());
  for (const Scores& p : points) {
    Replicator rep(p, metric);
    out.push_back(bootstrap_interval(rep, rng, stats, options.confidence));
  }
  return out;
}

double recovery_threshold(double baseline_iqm) {
  return baseline_iqm - kRecoveryMargin * std::abs(baseline_iqm);
}

bool recovers(const Interval& baseline, const Interval& candidate) {
  const bool close_enough = candidate.point >= recovery_threshold(baseline.point);
  const bool overlaps = candidate.low <= baseline.high && baseline.low <= candidate.high;
  return close_enough && overlaps;
}

std::string few_runs_caveat(int runs, double confidence) {
  const std::string n = std::to_string(runs) + (runs == 1 ? " seed" : " seeds");
  if (runs == 1) return n + ": the IQM is that seed's score, and its interval a single point";
  const bool mean = runs < 4;
  // P(at least runs - trim of the runs draws pick one given run): the binomial tail.
  const int trim = runs / 4;
  const double p = 1.0 / runs;
  double tail = 0;
  for (int j = runs - trim; j <= runs; ++j)
    tail += std::exp(std::lgamma(runs + 1.0) - std::lgamma(j + 1.0) - std::lgamma(runs - j + 1.0)) *
            std::pow(p, j) * std::pow(1 - p, runs - j);
  const bool range = tail > (1 - confidence) / 2;
  char ci[48];
  std::snprintf(ci, sizeof ci, "the %g%% CI", 100 * confidence);
  if (mean && range)
    return n + ": the IQM trims nothing (it is the mean), and " + ci +
           " is the min-max of the scores";
  if (mean) return n + ": the IQM trims nothing (it is the mean)";
  if (range) return n + ": " + ci + " is the min-max of the scores";
  return "";
}

std::optional<int> k_min(const Interval& baseline, std::span<const KScore> candidates) {
  std::optional<int> best;
  for (const KScore& c : candidates)
    if (recovers(baseline, c.iqm) && (!best || c.k < *best)) best = c.k;
  return best;
}

}  // namespace orthorl::rl
