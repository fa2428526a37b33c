#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <vector>

#include "rl/experiments/statistics.hpp"
#include "tensor/rng.hpp"

using namespace orthorl;
using namespace orthorl::rl;

namespace {
// One tolerance for every comparison of a computed statistic with a hand-computed value.
constexpr double kTol = 1e-12;
bool near(double a, double b) { return std::abs(a - b) <= kTol * std::max(1.0, std::abs(b)); }

Scores matrix(int rows, int cols, std::vector<double> v) {
  Scores s(rows, cols);
  std::copy(v.begin(), v.end(), s.data());
  return s;
}

// rliable's test matrices (tests/rliable/metrics_test.py).
const Scores kX = matrix(4, 2, {1, 2, 2, 2, 1, 1, 2, 1});
const Scores kY = matrix(3, 2, {1, 1, 2, 2, 3, 3});
}  // namespace

TEST_CASE("rliable's golden values: IQM, mean and median are 1.5 for x and 2 for y") {
  CHECK(near(aggregate_iqm(kX), 1.5));
  CHECK(near(aggregate_mean(kX), 1.5));
  CHECK(near(aggregate_median(kX), 1.5));
  CHECK(near(aggregate_iqm(kY), 2.0));
  CHECK(near(aggregate_mean(kY), 2.0));
  CHECK(near(aggregate_median(kY), 2.0));
}

TEST_CASE("probability of improvement of x over y is one third, and ties count one half") {
  CHECK(near(probability_of_improvement(kX, kY), 1.0 / 3));
  // U(x > y) + U(y > x) = n_x n_y per task.
  CHECK(near(probability_of_improvement(kY, kX), 2.0 / 3));
  // Identical columns are 0.5 by convention, and so is an all-ties comparison.
  CHECK(near(probability_of_improvement(kX, kX), 0.5));
  CHECK(near(probability_of_improvement(matrix(2, 1, {3, 3}), matrix(3, 1, {3, 3, 3})), 0.5));
  CHECK(near(probability_of_improvement(matrix(2, 1, {5, 6}), matrix(2, 1, {1, 2})), 1.0));
}

TEST_CASE("trim_mean drops floor(proportion n) values from each end like scipy") {
  // n = 10: 2.5 rounds down to 2, the mean of the 3rd to 8th values.
  const std::vector<double> ten = {100, 0, 7, 1, 6, 2, 5, 3, 4, 8};
  CHECK(near(trim_mean(ten, 0.25), (2 + 3 + 4 + 5 + 6 + 7) / 6.0));
  // scipy's documented example: trim_mean(arange(20), 0.1) = 9.5.
  std::vector<double> twenty(20);
  for (int i = 0; i < 20; ++i) twenty[i] = i;
  CHECK(near(trim_mean(twenty, 0.1), 9.5));
  // n = 5: 1.25 -> 1; n = 3: 0.75 -> 0, the plain mean.
  CHECK(near(trim_mean(std::vector<double>{9, 1, 2, 3, -50}, 0.25), 2.0));
  CHECK(near(trim_mean(std::vector<double>{1, 2, 30}, 0.25), 11.0));
  // The IQM of a matrix pools all runs x tasks into one trimmed mean.
  const Scores s = matrix(5, 2, {100, 0, 7, 1, 6, 2, 5, 3, 4, 8});
  CHECK(near(aggregate_iqm(s), trim_mean(ten, 0.25)));
}

TEST_CASE("optimality gap and median follow rliable's definitions") {
  // gamma - mean(min(x, 1)) = 1 - (0.5 + 1 + 1 + 0) / 4.
  CHECK(near(aggregate_optimality_gap(matrix(2, 2, {0.5, 2, 1, 0})), 0.375));
  CHECK(near(aggregate(Aggregate::kOptimalityGap, matrix(2, 2, {0.5, 2, 1, 0})), 0.375));
  // Median of per-task means: odd and even numbers of tasks.
  CHECK(near(aggregate_median(matrix(2, 3, {1, 6, 2, 1, 4, 4})), 3.0));
  CHECK(near(aggregate_median(matrix(1, 4, {1, 10, 3, 4})), 3.5));
}

TEST_CASE("percentile interpolates linearly between order statistics like NumPy") {
  std::vector<double> v = {4, 1, 5, 3, 2};
  CHECK(near(percentile(v, 2.5), 1.1));
  CHECK(near(percentile(v, 97.5), 4.9));
  CHECK(near(percentile(v, 50), 3.0));
  CHECK(near(percentile(v, 0), 1.0));
  CHECK(near(percentile(v, 100), 5.0));
  std::vector<double> w = {4, 2, 1, 3};
  CHECK(near(percentile(w, 40), 2.2));
}

TEST_CASE("the bootstrap is deterministic for a seed and differs between seeds") {
  const Scores s = matrix(5, 2, {1, 9, 4, 2, 8, 3, 5, 7, 6, 0});
  BootstrapOptions o;
  o.resamples = 2000;
  const Interval a = stratified_bootstrap(s, Aggregate::kIqm, o);
  const Interval b = stratified_bootstrap(s, Aggregate::kIqm, o);
  CHECK(a.low == b.low);
  CHECK(a.high == b.high);
  CHECK(near(a.point, aggregate_iqm(s)));
  CHECK(a.low < a.point);
  CHECK(a.point < a.high);
  o.seed = 1;
  const Interval c = stratified_bootstrap(s, Aggregate::kIqm, o);
  CHECK((c.low != a.low || c.high != a.high));
}

TEST_CASE("the interval of a constant matrix is a single point for every aggregate") {
  const Scores s = Scores::Constant(10, 2, 0.1);
  BootstrapOptions o;
  o.resamples = 1000;
  for (Aggregate m : {Aggregate::kIqm, Aggregate::kMean, Aggregate::kMedian}) {
    const Interval i = stratified_bootstrap(s, m, o);
    CHECK(i.point == 0.1);
    CHECK(i.low == 0.1);
    CHECK(i.high == 0.1);
  }
  const Interval g = stratified_bootstrap(s, Aggregate::kOptimalityGap, o);
  CHECK(g.low == g.point);
  CHECK(g.high == g.point);
}

TEST_CASE("the bootstrap resamples runs within each task, never across tasks") {
  // Task 0 all 0, task 1 all 1: every stratified replicate holds four of each, IQM 0.5.
  const Scores s = matrix(4, 2, {0, 1, 0, 1, 0, 1, 0, 1});
  BootstrapOptions o;
  o.resamples = 1000;
  const Interval i = stratified_bootstrap(s, Aggregate::kIqm, o);
  CHECK(i.low == 0.5);
  CHECK(i.high == 0.5);
}

TEST_CASE("95% intervals cover the true IQM of synthetic normal scores about 95% of the time") {
  // 200 experiments of 10 runs x 2 tasks from N(3, 1): the population IQM is 3 by symmetry.
  Rng rng(7, 0);
  BootstrapOptions o;
  o.resamples = 1000;
  int covered = 0;
  double width = 0;
  constexpr int kTrials = 200;
  for (int trial = 0; trial < kTrials; ++trial) {
    Scores s(10, 2);
    for (Eigen::Index i = 0; i < s.size(); ++i) s.data()[i] = 3 + rng.normal();
    o.seed = uint64_t(trial);
    const Interval ci = stratified_bootstrap(s, Aggregate::kIqm, o);
    covered += ci.low <= 3 && 3 <= ci.high;
    width += ci.high - ci.low;
  }
  const double coverage = double(covered) / kTrials;
  // Percentile intervals under-cover a little at 10 runs; a point interval or min-max fails.
  CHECK(coverage >= 0.80);
  CHECK(coverage <= 0.99);
  // The mean width is near 2 x 1.96 x the IQM's standard error (about 0.24 at n = 20).
  CHECK(width / kTrials > 0.6);
  CHECK(width / kTrials < 1.3);
}

TEST_CASE("a curve bootstraps every evaluation point from one continuing stream") {
  const Scores spread = matrix(10, 1, {1, 4, 9, 16, 25, 36, 49, 64, 81, 100});
  const std::vector<Scores> points = {spread, spread, Scores::Constant(10, 1, 7.0)};
  BootstrapOptions o;
  o.resamples = 500;
  const std::vector<Interval> c = stratified_bootstrap_curve(points, Aggregate::kIqm, o);
  REQUIRE(c.size() == 3);
  // The first point draws what a single bootstrap draws; the second, the next replicates.
  const Interval first = stratified_bootstrap(points[0], Aggregate::kIqm, o);
  CHECK(c[0].low == first.low);
  CHECK(c[0].high == first.high);
  CHECK(c[1].point == c[0].point);
  CHECK((c[1].low != c[0].low || c[1].high != c[0].high));
  CHECK(c[2].low == 7.0);
  CHECK(c[2].high == 7.0);
  // Points of different shapes are refused.
  const std::vector<Scores> ragged = {matrix(4, 1, {1, 2, 3, 4}), matrix(3, 1, {1, 2, 3})};
  CHECK_THROWS_AS(stratified_bootstrap_curve(ragged, Aggregate::kIqm, o), std::invalid_argument);
}

TEST_CASE("k_min is the smallest k whose IQM is within 5% of the baseline and whose CI overlaps") {
  const Interval base{100, 90, 110};
  // Given out of order: k = 1 fails, 2 and 4 recover.
  const std::vector<KScore> c = {{4, {99, 92, 104}}, {1, {50, 40, 60}}, {2, {96, 85, 105}}};
  CHECK(k_min(base, c) == 2);
  // At least 95% of the baseline but a disjoint interval: not recovered.
  CHECK_FALSE(recovers({100, 99, 101}, {96, 95.5, 96.5}));
  // Overlapping intervals but below 95%: not recovered.
  CHECK_FALSE(recovers({100, 50, 150}, {90, 40, 140}));
  // Touching intervals count as overlapping.
  CHECK(recovers({100, 99, 101}, {98, 97, 99}));
  // None recovers.
  CHECK_FALSE(k_min(base, std::vector<KScore>{{1, {50, 40, 60}}}).has_value());
}

TEST_CASE("k_min on negative returns allows 5% of the baseline's magnitude below it") {
  // Acrobot-like: baseline -89; the threshold is -89 - 4.45 = -93.45.
  const Interval base{-89, -95, -85};
  CHECK(near(recovery_threshold(-89), -93.45));
  const std::vector<KScore> c = {
      {1, {-500, -500, -480}}, {2, {-92, -99, -88}}, {3, {-90, -94, -87}}};
  // 0.95 x (-89) = -84.55 would demand beating the baseline; -92 recovers under our rule.
  CHECK(k_min(base, c) == 2);
  CHECK_FALSE(recovers(base, {-94, -99, -90}));
}

TEST_CASE("bad statistics input is refused with the bad value named") {
  Scores s = matrix(2, 1, {1, 2});
  s(1, 0) = std::nan("");
  CHECK_THROWS_AS(aggregate_iqm(s), std::invalid_argument);
  CHECK_THROWS_AS(aggregate_iqm(Scores(0, 2)), std::invalid_argument);
  BootstrapOptions o;
  o.resamples = 0;
  CHECK_THROWS_WITH_AS(stratified_bootstrap(kX, Aggregate::kIqm, o),
                       "bootstrap: resamples = 0; expected at least 1", std::invalid_argument);
  o.resamples = 10;
  o.confidence = 1;
  CHECK_THROWS_AS(stratified_bootstrap(kX, Aggregate::kIqm, o), std::invalid_argument);
  CHECK_THROWS_AS(trim_mean(std::vector<double>{1, 2}, 0.5), std::invalid_argument);
  CHECK_THROWS_AS(probability_of_improvement(kX, matrix(1, 1, {1})), std::invalid_argument);
}

TEST_CASE("few seeds: the caveat says what the IQM and its interval become, as bootstrap does") {
  // Distinct scores 100, 137, 248, ...
  auto scores = [](int n) {
    std::vector<double> v;
    for (int i = 0; i < n; ++i) v.push_back(100.0 + 37.0 * i * i);
    return v;
  };
  // 2 and 3 seeds: the IQM is the mean, and the 95% interval is exactly the range.
  for (int n : {2, 3}) {
    CAPTURE(n);
    const std::vector<double> v = scores(n);
    const Interval ci = stratified_bootstrap(matrix(n, 1, v), Aggregate::kIqm);
    CHECK(near(ci.point, std::accumulate(v.begin(), v.end(), 0.0) / n));
    CHECK(ci.low == v.front());
    CHECK(ci.high == v.back());
    CHECK(few_runs_caveat(n, 0.95) == std::to_string(n) + " seeds: the IQM trims nothing (it is "
                                      "the mean), and the 95% CI is the min-max of the scores");
  }
  // 4 seeds: the IQM trims one from each end, but 3 draws of one run out of 4 (5% each way)
  // still make the interval the range.
  const Interval ci4 = stratified_bootstrap(matrix(4, 1, scores(4)), Aggregate::kIqm);
  CHECK(ci4.low == scores(4).front());
  CHECK(ci4.high == scores(4).back());
  CHECK(few_runs_caveat(4, 0.95) == "4 seeds: the 95% CI is the min-max of the scores");
  // From 5 seeds on, both mean what they say: the interval is inside the range.
  const Interval ci5 = stratified_bootstrap(matrix(5, 1, scores(5)), Aggregate::kIqm);
  CHECK(ci5.low > scores(5).front());
  CHECK(ci5.high < scores(5).back());
  CHECK(few_runs_caveat(5, 0.95).empty());
  CHECK(few_runs_caveat(10, 0.95).empty());
  CHECK(few_runs_caveat(1, 0.95).find("a single point") != std::string::npos);
  // A wider interval reaches the range with more seeds.
  BootstrapOptions wide;
  wide.confidence = 0.999;
  const Interval ci999 = stratified_bootstrap(matrix(5, 1, scores(5)), Aggregate::kIqm, wide);
  CHECK(ci999.low == scores(5).front());
  CHECK(ci999.high == scores(5).back());
  CHECK(few_runs_caveat(5, 0.999) == "5 seeds: the 99.9% CI is the min-max of the scores");
  CHECK(few_runs_caveat(7, 0.999).empty());
}
