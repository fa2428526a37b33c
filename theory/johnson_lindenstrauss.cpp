#include "theory/johnson_lindenstrauss.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "nn/ortho_projection.hpp"
#include "theory/low_rank_target.hpp"

namespace orthorl::theory {

namespace {

constexpr double kSlackSigmas = 3;  // sampling slack on the frequency, in binomial std errors

// The smallest eps in (0, 1) with bound >= 1/2 at width k, by bisection; NaN where the lemma
// gives less than 1/2 for every eps < 1.
double eps_at_half(int k, int points) {
  double lo = 0, hi = 1 - 1e-9;
  if (jl_lower_bound(k, points, hi) < 0.5) return std::numeric_limits<double>::quiet_NaN();
  for (int it = 0; it < 50; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (jl_lower_bound(k, points, mid) >= 0.5)
      hi = mid;
    else
      lo = mid;
  }
  return hi;
}

}  // namespace

double jl_lower_bound(int k, int points, double eps) {
  ORTHORL_CHECK(eps > 0 && eps < 1,
                "jl_lower_bound: eps = " + std::to_string(eps) + "; accepted: 0 < eps < 1");
  const double pairs = 0.5 * points * (points - 1);
  const double below = std::exp(0.5 * k * (eps + std::log(1 - eps)));
  const double above = std::exp(0.5 * k * (std::log(1 + eps) - eps));
  return 1 - pairs * (below + above);
}

Check johnson_lindenstrauss(const JlConfig& cfg) {
  ORTHORL_CHECK(cfg.points >= 2 && cfg.trials >= 1 && !cfg.ks.empty(),
                "johnson_lindenstrauss: points = " + std::to_string(cfg.points) + ", trials = " +
                    std::to_string(cfg.trials) + "; accepted: points >= 2, trials >= 1, a width");
  Rng data_rng(cfg.seed, kStreamData), basis_rng(cfg.seed, Rng::kStreamProjection);
  const Tensor64 x = Tensor64::from_matrix(gaussian(cfg.points, cfg.d, data_rng));  // (N, D)
  std::vector<double> ks, mean_dist, worst_dist, freq, bound, slack_bound, eps_half;
  double ratio_sum = 0, ratio_count = 0, worst_margin = 1e300;
  for (int k : cfg.ks) {
    double dist_sum = 0, dist_max = 0;
    int successes = 0;
    for (int trial = 0; trial < cfg.trials; ++trial) {
      // h = sqrt(D/k) B^T x for every point, through the projection module.
      nn::OrthoProjectionT<double> proj(cfg.d, k, nn::ProjectionMode::kFixed,
                                        nn::ProjectionInit::kQr, basis_rng);
      autograd::Tape<double> tape;
      const Mat h = tape.value(proj.forward(tape, tape.leaf(x))).mat() *
                    (cfg.scale * std::sqrt(double(cfg.d) / k));
      // The worst distortion of a squared distance over all pairs.
      double distortion = 0;
      for (int i = 0; i < cfg.points; ++i)
        for (int j = i + 1; j < cfg.points; ++j) {
          const double ratio =
              (h.row(i) - h.row(j)).squaredNorm() / (x.mat().row(i) - x.mat().row(j)).squaredNorm();
          distortion = std::max(distortion, std::abs(ratio - 1));
          ratio_sum += ratio;
          ratio_count += 1;
        }
      dist_sum += distortion;
      dist_max = std::max(dist_max, distortion);
      successes += distortion <= cfg.eps;
    }
    // The observed frequency against the lemma, allowing for sampling error.
    const double b = jl_lower_bound(k, cfg.points, cfg.eps);
    const double p = std::clamp(b, 0.0, 1.0);
    const double lower = b - kSlackSigmas * std::sqrt(p * (1 - p) / cfg.trials);
    const double f = double(successes) / cfg.trials;
    ks.push_back(k);
    mean_dist.push_back(dist_sum / cfg.trials);
    worst_dist.push_back(dist_max);
    freq.push_back(f);
    bound.push_back(b);
    slack_bound.push_back(lower);
    eps_half.push_back(eps_at_half(k, cfg.points));
    worst_margin = std::min(worst_margin, f - lower);
  }
  Check c;
  c.name = "johnson_lindenstrauss";
  c.claim =
      "sqrt(D/k) B^T keeps all " + std::to_string(cfg.points * (cfg.points - 1) / 2) +
      " pairwise squared distances within 1 +- " + format_number(cfg.eps) +
      " at least as often as the lemma says (frequency at k = " + std::to_string(cfg.ks.back()) +
      " vs bound - 3 s.e.; every k checked)";
  c.value = freq.back();
  c.tolerance = slack_bound.back();
  c.relation = Relation::kAtLeast;
  c.ok = holds(c.value, c.tolerance, c.relation) && worst_margin >= 0;
  c.figures = {{"lemma_bound", bound.back()},
               {"frequency", freq.back()},
               {"worst_margin_over_k", worst_margin},
               {"mean_squared_distance_ratio", ratio_sum / ratio_count},
               {"eps", cfg.eps},
               {"trials", double(cfg.trials)}};
  c.series = {{"k", ks},
              {"mean_max_distortion", mean_dist},
              {"worst_max_distortion", worst_dist},
              {"frequency", freq},
              {"lemma_bound", bound},
              {"lemma_eps_at_half", eps_half}};
  return c;
}

}  // namespace orthorl::theory
