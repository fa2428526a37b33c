// Agent: what an RL algorithm gives the shared run machinery (rl/core/run.hpp). The algorithm
// alone lives in the agent's file; the run directory, evaluation, diagnostics, progress,
// signals, checkpoints and resume are the machinery's.
#pragma once

#include <cstdint>

#include "rl/core/evaluator.hpp"
#include "rl/core/run_writer.hpp"
#include "tensor/archive.hpp"

namespace orthorl::rl {

class Agent {
 public:
  virtual ~Agent() = default;

  // A fresh run: reset the training envs with the run's seed.
  virtual void start(uint64_t seed) = 0;
  // One iteration of the algorithm (DQN: act, store, learn, sync; PPO: a rollout and its
  // update); env_steps() grows by the steps it took.
  virtual void iterate() = 0;
  virtual int64_t env_steps() const = 0;
  // The evaluation policy on a batch of observations (E, O): actions and the features it saw.
  virtual void evaluation_policy(const Tensor& obs, PolicyStep& out) = 0;
  // The agent's own metrics columns since the previous row; then starts a new row.
  virtual void log(MetricsRow& row) = 0;
  // Everything the rest of the run depends on (parameters, optimizer, buffers, envs, random
  // streams, counters), as fields of the run's checkpoint.
  virtual void archive(Archive& ar) = 0;
};

}  // namespace orthorl::rl
