// Rng: the one random engine of orthorl, with samplers of our own.
//
// Engine: xoshiro256** (Blackman and Vigna, 2018), 256 bits of state, period 2^256 - 1.
// Seeding: the state is four successive outputs of splitmix64 started at
//   x0 = splitmix64_mix(seed) ^ splitmix64_mix(stream + 0x9E3779B97F4A7C15),
// so (seed, stream) pairs name independent streams. The stream rule used across orthorl:
//   stream = kStream<Consumer> + index   (see the constants below), e.g. training env i of a
//   run with seed s draws from Rng(s, kStreamEnv + i).
// Samplers never use std::*_distribution (their output differs between standard libraries):
//   uniform()       53 high bits / 2^53, in [0, 1)
//   uniform_float() 24 high bits / 2^24, in [0, 1)
//   integer(n)      Lemire's nearly-divisionless method with rejection, exactly uniform in [0, n)
//   normal()        Box-Muller on (1 - u1, u2), both sines and cosines used in turn
//   categorical(p)  inverse CDF over the given weights (need not be normalised)
#pragma once

#include <cstdint>
#include <span>

namespace orthorl {

class Rng {
 public:
  // Named stream offsets so that consumers of one seed never share a stream.
  static constexpr uint64_t kStreamInit = 0;            // parameter initialisation
  static constexpr uint64_t kStreamProjection = 1;      // the bottleneck basis B
  static constexpr uint64_t kStreamAgent = 2;           // exploration, minibatch sampling
  static constexpr uint64_t kStreamEnv = 1'000;         // + env index: training envs
  static constexpr uint64_t kStreamEvalEnv = 100'000;   // + env index: evaluation envs

  explicit Rng(uint64_t seed = 0, uint64_t stream = 0);

  uint64_t next();           // 64 raw bits
  double uniform();          // [0, 1)
  float uniform_float();     // [0, 1)
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  uint64_t integer(uint64_t n);  // [0, n), n > 0
  double normal();           // N(0, 1)
  int categorical(std::span<const double> weights);
  bool bernoulli(double p) { return uniform() < p; }

  // The whole state, for checkpoints (all 8-byte fields: no padding reaches a file).
  struct State {
    uint64_t s[4];
    double spare;
    uint64_t has_spare;
  };
  State state() const { return {{s_[0], s_[1], s_[2], s_[3]}, spare_, has_spare_}; }
  void set_state(const State& st);
  // The same state as named fields of a checkpoint (tensor/archive.hpp).
  template <typename Archive>
  void archive(Archive& ar) {
    ar("s", s_);
    ar("spare", spare_);
    ar("has_spare", has_spare_);
  }

 private:
  uint64_t s_[4];
  double spare_ = 0;
  bool has_spare_ = false;
};

// splitmix64's output function, also used to hash seeds.
uint64_t splitmix64_mix(uint64_t z);

}  // namespace orthorl
