#include "theory/initializers.hpp"

#include <algorithm>
#include <cmath>

#include "nn/ortho_projection.hpp"
#include "tensor/linalg.hpp"

namespace orthorl::theory {

namespace {

constexpr double kOrthonormalTolerance = 1e-12;  // max |B^T B - I| in float64
constexpr double kKsCritical = 1.949;        // sqrt(ln(2 / alpha) / 2), alpha = 0.001 (asymptotic)
constexpr double kCdfTwinTolerance = 1e-10;  // closed form against Simpson quadrature
constexpr int kSimpsonIntervals = 2000;

// max |B^T B - I| by a plain triple loop, the brute-force twin of linalg::orthonormality_error.
double loop_orthonormality_error(const Tensor64& b) {
  const int d = b.dim(0), k = b.dim(1);
  double worst = 0;
  for (int j = 0; j < k; ++j)
    for (int l = 0; l < k; ++l) {
      double dot = 0;
      for (int i = 0; i < d; ++i) dot += b.at(i, j) * b.at(i, l);
      worst = std::max(worst, std::abs(dot - (j == l ? 1.0 : 0.0)));
    }
  return worst;
}

// The same CDF by Simpson quadrature of the density (1 - t^2)^((D - 3) / 2) on [-1, x].
double simpson_cdf(int d, double x) {
  auto integral = [d](double hi) {
    const double h = (hi + 1) / kSimpsonIntervals;
    double s = 0;
    for (int i = 0; i <= kSimpsonIntervals; ++i) {
      const double t = -1 + i * h;
      const double w = (i == 0 || i == kSimpsonIntervals) ? 1 : (i % 2 ? 4 : 2);
      s += w * std::pow(std::max(0.0, 1 - t * t), 0.5 * (d - 3));
    }
    return s * h / 3;
  };
  return integral(x) / integral(1.0);
}

// Kolmogorov-Smirnov distance of a sample to the coordinate law on the sphere of R^D.
double ks_distance(std::vector<double> xs, int d) {
  std::sort(xs.begin(), xs.end());
  const double n = double(xs.size());
  double worst = 0;
  for (size_t i = 0; i < xs.size(); ++i) {
    const double f = sphere_coordinate_cdf(d, xs[i]);
    worst = std::max({worst, f - double(i) / n, double(i + 1) / n - f});
  }
  return worst;
}

}  // namespace

InitConfig init_defaults() {
  InitConfig cfg;
  for (auto init : {nn::ProjectionInit::kQr, nn::ProjectionInit::kSvd, nn::ProjectionInit::kPolar})
    cfg.sources.push_back({nn::to_string(init), [init](int d, int k, Rng& rng) {
                             return nn::orthonormal_basis(d, k, init, rng);
                           }});
  return cfg;
}

double sphere_coordinate_cdf(int d, double t) {
  ORTHORL_CHECK(d >= 3 && d % 2 == 1, "sphere_coordinate_cdf: D = " + std::to_string(d) +
                                          "; accepted: odd D >= 3 (the closed form needs it)");
  // int_{-1}^{t} (1 - s^2)^n ds = sum_j C(n, j) (-1)^j (t^(2j+1) + 1) / (2j + 1), n = (D - 3)/2.
  const int n = (d - 3) / 2;
  double num = 0, den = 0, binom = 1;
  for (int j = 0; j <= n; ++j) {
    const double sign = j % 2 ? -1 : 1;
    num += binom * sign * (std::pow(t, 2 * j + 1) + 1) / (2 * j + 1);
    den += binom * sign * 2.0 / (2 * j + 1);
    binom = binom * (n - j) / (j + 1);
  }
  return num / den;
}

Check init_orthonormal(const InitConfig& cfg) {
  Rng rng(cfg.seed, Rng::kStreamProjection);
  Check c;
  double worst_loop = 0, worst_eigen = 0;
  for (const auto& [name, source] : cfg.sources) {
    // Every shape, several draws: the loop's and Eigen's max |B^T B - I|.
    double worst = 0;
    for (const auto& [d, k] : cfg.shapes)
      for (int draw = 0; draw < cfg.draws; ++draw) {
        const Tensor64 b = source(d, k, rng);
        const double loop = loop_orthonormality_error(b);
        const double eigen = linalg::orthonormality_error<double>(b.mat());
        worst = std::max({worst, loop, eigen});
        worst_loop = std::max(worst_loop, loop);
        worst_eigen = std::max(worst_eigen, eigen);
      }
    c.figures.push_back({"max_error_" + name, worst});
  }
  c.name = "init_orthonormal";
  std::string names;
  for (const auto& [name, unused] : cfg.sources) names += (names.empty() ? "" : ", ") + name;
  c.claim = "inits " + names + " give B^T B = I (max |B^T B - I| over " +
            std::to_string(cfg.draws) + " draws of each of " + std::to_string(cfg.shapes.size()) +
            " shapes, by Eigen and by a plain loop, float64)";
  c.value = std::max(worst_loop, worst_eigen);
  c.tolerance = kOrthonormalTolerance;
  c.ok = holds(c.value, c.tolerance, c.relation);
  c.figures.push_back({"max_error_loop", worst_loop});
  c.figures.push_back({"max_error_eigen", worst_eigen});
  return c;
}

Check init_uniform(const InitConfig& cfg) {
  ORTHORL_CHECK(cfg.k >= 1 && cfg.k <= cfg.d && cfg.samples >= 1,
                "init_uniform: k = " + std::to_string(cfg.k) + ", D = " + std::to_string(cfg.d) +
                    ", samples = " + std::to_string(cfg.samples) +
                    "; accepted: 1 <= k <= D, samples >= 1");
  // The closed-form CDF against quadrature on a grid of [-1, 1].
  double cdf_twin = 0;
  for (int i = 0; i <= 20; ++i) {
    const double t = -1 + 0.1 * i;
    cdf_twin =
        std::max(cdf_twin, std::abs(sphere_coordinate_cdf(cfg.d, t) - simpson_cdf(cfg.d, t)));
  }
  // One coordinate per independently drawn basis, cycling through columns and rows.
  Rng rng(cfg.seed, Rng::kStreamProjection);
  const double critical = kKsCritical / std::sqrt(double(cfg.samples));
  Check c;
  double worst = 0;
  for (const auto& [name, source] : cfg.sources) {
    std::vector<double> xs;
    for (int s = 0; s < cfg.samples; ++s) {
      const Tensor64 b = source(cfg.d, cfg.k, rng);
      xs.push_back(b.at((s / cfg.k) % cfg.d, s % cfg.k));
    }
    const double ks = ks_distance(xs, cfg.d);
    worst = std::max(worst, ks);
    c.figures.push_back({"ks_" + name, ks});
  }
  c.name = "init_uniform";
  c.claim = "columns uniform on the sphere: KS distance of " + std::to_string(cfg.samples) +
            " coordinates (D = " + std::to_string(cfg.d) +
            ") to the Beta law, worst init, below "
            "the 0.1% critical value; closed-form CDF matches quadrature";
  c.value = worst;
  c.tolerance = critical;
  c.ok = holds(c.value, c.tolerance, c.relation) && cdf_twin <= kCdfTwinTolerance;
  c.figures.push_back({"cdf_closed_form_vs_quadrature", cdf_twin});
  c.figures.push_back({"ks_critical_value", critical});
  return c;
}

}  // namespace orthorl::theory
