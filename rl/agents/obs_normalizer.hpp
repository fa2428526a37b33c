// ObsNormalizer: running observation normalisation, as Gymnasium's NormalizeObservation wrapper
// (and its RunningMeanStd) computes it under CleanRL's ppo_continuous_action.py, with CleanRL's
// clip of the result:
//   statistics  mean (O) = 0, var (O) = 1, count = 1e-4 at the start; a batch of B rows merges
//               in by the parallel rule (Chan et al. 1979): with the batch's mean m_b and
//               population variance v_b, d = m_b - mean, n = count + B,
//               mean += d B / n,  var = (var count + v_b B + d^2 count B / n) / n,  count = n
//   normalise   clip((x - mean) / sqrt(var + 1e-8), -clip, clip)
// One statistic serves every env of a vector env (as Brax's normaliser serves all of its envs;
// CleanRL's wrapper keeps one per env), kept in float64 and merged once per vector step with the
// N observations in env order, so it is the same at any thread count. O = observation size.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "tensor/archive.hpp"

namespace orthorl::rl {

class ObsNormalizer {
 public:
  static constexpr double kInitialCount = 1e-4, kEpsilon = 1e-8;

  ObsNormalizer() = default;
  ObsNormalizer(int size, double clip);

  // Merges the rows of batch (B, O) into the statistics.
  void update(std::span<const float> batch);
  // out (B, O) = the normalised rows of in (B, O); in and out may be the same.
  void normalize(std::span<const float> in, std::span<float> out) const;

  std::span<const double> mean() const { return mean_; }
  std::span<const double> var() const { return var_; }
  double count() const { return count_; }

  // Checkpoints: the size and clip (which must match), the count, mean and var.
  void archive(Archive& ar);

 private:
  int size_ = 0;
  double clip_ = 10;
  double count_ = kInitialCount;
  std::vector<double> mean_, var_;
  std::vector<double> batch_mean_, batch_var_;  // scratch of update(), kept between calls
};

}  // namespace orthorl::rl
