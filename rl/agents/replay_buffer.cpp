#include "rl/agents/replay_buffer.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>

#include "tensor/archive.hpp"

namespace orthorl::rl {

ReplayBuffer::ReplayBuffer(int capacity, int obs_size)
    : capacity_(capacity),
      obs_size_(obs_size),
      obs_(size_t(capacity) * obs_size),
      next_obs_(size_t(capacity) * obs_size),
      reward_(capacity),
      action_(capacity),
      terminated_(capacity) {
  if (capacity < 1 || obs_size < 1)
    throw std::invalid_argument("ReplayBuffer: capacity and obs_size must be >= 1");
}

void ReplayBuffer::add(std::span<const float> obs, int action, float reward,
                       std::span<const float> next_obs, bool terminated) {
  std::copy(obs.begin(), obs.end(), obs_.begin() + size_t(next_) * obs_size_);
  std::copy(next_obs.begin(), next_obs.end(), next_obs_.begin() + size_t(next_) * obs_size_);
  action_[next_] = action;
  reward_[next_] = reward;
  terminated_[next_] = terminated;
  next_ = (next_ + 1) % capacity_;
  size_ = std::min(size_ + 1, capacity_);
}

void ReplayBuffer::sample(int batch_size, Rng& rng, Batch& out) const {
  if (size_ == 0) throw std::logic_error("ReplayBuffer::sample: the buffer is empty");
  out.obs.resize(Shape{batch_size, obs_size_});
  out.next_obs.resize(Shape{batch_size, obs_size_});
  out.reward.resize(Shape{batch_size, 1});
  out.not_terminated.resize(Shape{batch_size, 1});
  out.action.resize(batch_size);
  for (int b = 0; b < batch_size; ++b) {
    const int i = int(rng.integer(uint64_t(size_)));
    std::memcpy(out.obs.data() + size_t(b) * obs_size_, obs_.data() + size_t(i) * obs_size_,
                sizeof(float) * obs_size_);
    std::memcpy(out.next_obs.data() + size_t(b) * obs_size_,
                next_obs_.data() + size_t(i) * obs_size_, sizeof(float) * obs_size_);
    out.action[b] = action_[i];
    out.reward[b] = reward_[i];
    out.not_terminated[b] = terminated_[i] ? 0.0f : 1.0f;
  }
}

void ReplayBuffer::archive(Archive& ar) {
  int capacity = capacity_, obs_size = obs_size_;
  ar("capacity", capacity)("obs_size", obs_size);
  if (capacity != capacity_ || obs_size != obs_size_)
    ar.fail("capacity", "a buffer of capacity " + std::to_string(capacity) + " and obs size " +
                            std::to_string(obs_size) + "; this run has " +
                            std::to_string(capacity_) + " and " + std::to_string(obs_size_));
  ar("size", size_)("next", next_);
  ar("obs", obs_)("next_obs", next_obs_)("reward", reward_)("action", action_);
  ar("terminated", terminated_);
  const size_t n = size_t(capacity_);
  if (size_ < 0 || size_ > capacity_ || next_ < 0 || next_ >= capacity_ ||
      obs_.size() != n * obs_size_ || next_obs_.size() != n * obs_size_ || reward_.size() != n ||
      action_.size() != n || terminated_.size() != n)
    ar.fail("size", "the stored sizes do not describe a buffer of capacity " +
                        std::to_string(capacity_));
}

}  // namespace orthorl::rl
