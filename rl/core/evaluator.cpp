#include "rl/core/evaluator.hpp"

#include <cmath>
#include <limits>

#include "envs/registry.hpp"

namespace orthorl::rl {

envs::VectorEnv::Factory env_factory(const RunConfig& c) {
  const envs::EnvOptions options = envs::EnvOptions::parse(c.env_option_list());
  return [id = c.env, options] { return envs::make(id, options); };
}

Evaluator::Evaluator(const RunConfig& c)
    : envs_(c.test_envs, env_factory(c), c.threads), test_epsilon_(c.test_epsilon) {}

Evaluation Evaluator::run_seeded(uint64_t seed, const Policy& policy, const Observer& observe) {
  const int e = envs_.num_envs(), o = envs_.obs_size();
  const bool discrete = envs_.action_space().kind == envs::Space::Kind::kDiscrete;
  const int num_actions = envs_.action_space().n;
  envs_.reset(seed);
  Rng rng(seed, Rng::kStreamAgent);
  Evaluation out;
  out.returns.assign(e, 0.0);
  out.lengths.assign(e, 0);
  std::vector<uint8_t> running(e, 1);
  std::vector<float> zrows, hrows;
  int alive = e, rows = 0, z_cols = 0, h_cols = 0;
  for (int t = 0; alive > 0; ++t) {
    // The policy's actions on the current observations.
    obs_.resize(Shape{e, o});
    std::copy(envs_.obs().begin(), envs_.obs().end(), obs_.data());
    policy(obs_, step_);
    if (discrete && test_epsilon_ > 0)
      for (int i = 0; i < e; ++i)
        if (rng.uniform() < test_epsilon_) step_.actions[i] = int(rng.integer(uint64_t(num_actions)));
    if (observe) observe(t, step_, running);
    // Features of the running episodes, every 10th step.
    if (t % 10 == 0) {
      const Tensor& z = *step_.z;
      const Tensor& h = *step_.h;
      z_cols = z.cols();
      h_cols = h.cols();
      for (int i = 0; i < e && rows < kMaxFeatureRows; ++i)
        if (running[i]) {
          zrows.insert(zrows.end(), z.data() + int64_t(i) * z_cols, z.data() + int64_t(i + 1) * z_cols);
          hrows.insert(hrows.end(), h.data() + int64_t(i) * h_cols, h.data() + int64_t(i + 1) * h_cols);
          ++rows;
        }
    }
    if (discrete) {
      envs_.step(std::span<const int>(step_.actions));
    } else {
      envs_.step(std::span<const float>(step_.box));
    }
    for (int i = 0; i < e; ++i)
      if (running[i]) {
        out.returns[i] += envs_.rewards()[i];
        ++out.lengths[i];
        if (envs_.done(i)) running[i] = 0, --alive;
      }
  }
  out.z = Eigen::Map<const MatrixRM<float>>(zrows.data(), rows, z_cols);
  out.h = Eigen::Map<const MatrixRM<float>>(hrows.data(), rows, h_cols);
  return out;
}

namespace {
double mean_row_norm(const MatrixRM<float>& x) {
  if (x.rows() == 0) return std::numeric_limits<double>::quiet_NaN();
  return x.cast<double>().rowwise().norm().mean();
}
}  // namespace

FeatureDiagnostics diagnose(const Evaluation& e) {
  FeatureDiagnostics d;
  d.rank = effective_rank<float>(e.h, int(e.h.cols()));
  d.z_norm = mean_row_norm(e.z);
  d.h_norm = mean_row_norm(e.h);
  return d;
}

}  // namespace orthorl::rl
