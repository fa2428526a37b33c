#include "rl/replay_buffer.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>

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

namespace {
template <typename U>
void append(std::string& s, const std::vector<U>& v) {
  s.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(U));
}
template <typename U>
void take(const std::string& s, size_t& pos, std::vector<U>& v) {
  const size_t n = v.size() * sizeof(U);
  if (pos + n > s.size()) throw std::invalid_argument("replay buffer snapshot is truncated");
  std::memcpy(v.data(), s.data() + pos, n);
  pos += n;
}
}  // namespace

std::string ReplayBuffer::serialize() const {
  std::string s;
  const int32_t header[4] = {capacity_, obs_size_, size_, next_};
  s.append(reinterpret_cast<const char*>(header), sizeof header);
  append(s, obs_);
  append(s, next_obs_);
  append(s, reward_);
  append(s, action_);
  append(s, terminated_);
  return s;
}

void ReplayBuffer::deserialize(const std::string& bytes) {
  int32_t header[4];
  if (bytes.size() < sizeof header)
    throw std::invalid_argument("replay buffer snapshot is truncated");
  std::memcpy(header, bytes.data(), sizeof header);
  if (header[0] != capacity_ || header[1] != obs_size_)
    throw std::invalid_argument("replay buffer snapshot has capacity " + std::to_string(header[0]) +
                                " and obs size " + std::to_string(header[1]) +
                                ", this run has " + std::to_string(capacity_) + " and " +
                                std::to_string(obs_size_));
  size_ = header[2];
  next_ = header[3];
  size_t pos = sizeof header;
  take(bytes, pos, obs_);
  take(bytes, pos, next_obs_);
  take(bytes, pos, reward_);
  take(bytes, pos, action_);
  take(bytes, pos, terminated_);
  if (pos != bytes.size()) throw std::invalid_argument("replay buffer snapshot has trailing bytes");
}

}  // namespace orthorl::rl
