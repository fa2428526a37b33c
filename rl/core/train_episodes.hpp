// The training episodes that ended since the last metrics row: every agent's train_return_mean
// and train_episodes columns, and part of its checkpoint.
#pragma once

#include <cstdint>
#include <limits>

#include "envs/vector_env.hpp"
#include "rl/core/run_writer.hpp"

namespace orthorl::rl {

class TrainEpisodes {
 public:
  // After a vector step: the undiscounted return of each episode that it ended, in env order.
  void add_ended(const envs::VectorEnv& envs) {
    for (int i = 0; i < envs.num_envs(); ++i)
      if (envs.done(i)) {
        return_sum_ += envs.episode_return()[size_t(i)];
        ++episodes_;
      }
  }
  // train_return_mean (NaN when none ended) and train_episodes; then starts a new row.
  void log(MetricsRow& row) {
    row.set("train_return_mean", episodes_ ? return_sum_ / double(episodes_)
                                           : std::numeric_limits<double>::quiet_NaN());
    row.set("train_episodes", double(episodes_));
    return_sum_ = 0;
    episodes_ = 0;
  }
  template <typename Archive>
  void archive(Archive& ar) {
    ar("return_sum", return_sum_)("episodes", episodes_);
  }

 private:
  double return_sum_ = 0;
  int64_t episodes_ = 0;
};

}  // namespace orthorl::rl
