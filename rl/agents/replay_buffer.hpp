// ReplayBuffer: a ring of the last `capacity` transitions, sampled uniformly with replacement.
// Shapes: O = observation size, B = batch size.
// A transition is (s, a, r, s', terminated): s' is the observation the step produced (the final
// observation when the episode ended), and terminated alone (not truncation) stops bootstrapping.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "tensor/archive.hpp"
#include "tensor/rng.hpp"
#include "tensor/tensor.hpp"

namespace orthorl::rl {

class ReplayBuffer {
 public:
  ReplayBuffer(int capacity, int obs_size);

  void add(std::span<const float> obs, int action, float reward, std::span<const float> next_obs,
           bool terminated);
  int size() const { return size_; }
  int capacity() const { return capacity_; }

  // A uniform sample with replacement, written into caller-owned buffers (no allocation).
  struct Batch {
    Tensor obs, next_obs;     // (B, O)
    std::vector<int> action;  // (B)
    Tensor reward, not_terminated;  // (B, 1)
  };
  void sample(int batch_size, Rng& rng, Batch& out) const;

  // Contents and position, as checkpoint fields (tensor/archive.hpp).
  void archive(Archive& ar);

 private:
  int capacity_, obs_size_;
  int size_ = 0, next_ = 0;  // number stored, slot of the next write
  std::vector<float> obs_, next_obs_, reward_;
  std::vector<int> action_;
  std::vector<uint8_t> terminated_;
};

}  // namespace orthorl::rl
