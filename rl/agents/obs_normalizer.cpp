#include "rl/agents/obs_normalizer.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace orthorl::rl {

ObsNormalizer::ObsNormalizer(int size, double clip)
    : size_(size),
      clip_(clip),
      mean_(size_t(size), 0.0),
      var_(size_t(size), 1.0),
      batch_mean_(size_t(size)),
      batch_var_(size_t(size)) {
  if (size < 1 || !(clip > 0))
    throw std::invalid_argument("ObsNormalizer: size " + std::to_string(size) + ", clip " +
                                std::to_string(clip) + "; expected size >= 1 and clip > 0");
}

void ObsNormalizer::update(std::span<const float> batch) {
  const size_t o = size_t(size_);
  if (batch.empty() || batch.size() % o != 0)
    throw std::invalid_argument("ObsNormalizer::update: " + std::to_string(batch.size()) +
                                " floats for rows of " + std::to_string(o));
  const int64_t b = int64_t(batch.size() / o);
  // The batch's mean and population variance, column by column, rows in order.
  std::fill(batch_mean_.begin(), batch_mean_.end(), 0.0);
  std::fill(batch_var_.begin(), batch_var_.end(), 0.0);
  for (int64_t r = 0; r < b; ++r)
    for (size_t j = 0; j < o; ++j) batch_mean_[j] += batch[size_t(r) * o + j];
  for (size_t j = 0; j < o; ++j) batch_mean_[j] /= double(b);
  for (int64_t r = 0; r < b; ++r)
    for (size_t j = 0; j < o; ++j) {
      const double d = batch[size_t(r) * o + j] - batch_mean_[j];
      batch_var_[j] += d * d;
    }
  // The parallel merge of (mean, var, count) with (batch mean, batch var, B).
  const double n = count_ + double(b);
  for (size_t j = 0; j < o; ++j) {
    const double d = batch_mean_[j] - mean_[j];
    const double m2 = var_[j] * count_ + batch_var_[j] + d * d * count_ * double(b) / n;
    mean_[j] += d * double(b) / n;
    var_[j] = m2 / n;
  }
  count_ = n;
}

void ObsNormalizer::normalize(std::span<const float> in, std::span<float> out) const {
  const size_t o = size_t(size_);
  if (in.size() != out.size() || in.size() % o != 0)
    throw std::invalid_argument("ObsNormalizer::normalize: " + std::to_string(in.size()) +
                                " floats into " + std::to_string(out.size()) + " for rows of " +
                                std::to_string(o));
  for (size_t at = 0; at < in.size(); ++at) {
    const size_t j = at % o;
    const double x = (in[at] - mean_[j]) / std::sqrt(var_[j] + kEpsilon);
    out[at] = float(std::clamp(x, -clip_, clip_));
  }
}

void ObsNormalizer::archive(Archive& ar) {
  int size = size_;
  double clip = clip_, count = count_;
  std::vector<double> mean = mean_, var = var_;
  ar("size", size)("clip", clip);
  if (size != size_ || clip != clip_)
    ar.fail("clip", "holds size " + std::to_string(size) + " and clip " + std::to_string(clip) +
                        "; this run normalises " + std::to_string(size_) + " with clip " +
                        std::to_string(clip_));
  ar("count", count)("mean", mean)("var", var);
  if (mean.size() != mean_.size() || var.size() != var_.size())
    ar.fail("var", "mean or var is not of size " + std::to_string(size_));
  count_ = count, mean_ = std::move(mean), var_ = std::move(var);
}

}  // namespace orthorl::rl
