// Evaluator: scores a policy on the run's test envs and returns what the diagnostics need.
//
// E = test envs, O = observation size, D = encoder width, k = bottleneck width, R = feature rows.
// Evaluation number e resets the E test envs with seed kEvalSeed + e whatever the training seed,
// so every seed of a sweep is scored on the same episodes, and runs each to its end (one episode
// per env). Each step the policy maps the running batch of observations to actions (greedy for
// DQN, the mode for PPO) and hands over the features z and h it computed; with test_epsilon > 0
// a discrete action is replaced by a uniform one with that probability (Rng(kEvalSeed + e,
// Rng::kStreamAgent)); Box actions go to the envs as the policy gives them. Every 10th step the features of the episodes still running are kept, up
// to kMaxFeatureRows rows: the batch that the effective rank and the norms are computed from.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "envs/vector_env.hpp"
#include "rl/core/config.hpp"
#include "rl/core/effective_rank.hpp"
#include "tensor/tensor.hpp"

namespace orthorl::rl {

inline constexpr uint64_t kEvalSeed = 1'000'000'007;
inline constexpr int kMaxFeatureRows = 2048;

// What a policy hands back for one batch of observations: the actions of the env's kind.
struct PolicyStep {
  std::vector<int> actions;   // (E) Discrete actions
  std::vector<float> box;     // (E, numel) Box actions, row-major
  const Tensor* z = nullptr;  // (E, D) encoder features of this batch
  const Tensor* h = nullptr;  // (E, k) bottleneck features
  std::vector<float> value;   // (E) the policy's value estimate of each state (DQN: max_a Q;
                              // PPO: V), for the value manifolds; empty if it gives none
};

struct Evaluation {
  std::vector<double> returns;  // (E) undiscounted return of each episode
  std::vector<int> lengths;     // (E) its length in steps
  MatrixRM<float> z, h;         // (R, D), (R, k) features kept along the way
};

// Bottleneck diagnostics of one evaluation's features.
struct FeatureDiagnostics {
  EffectiveRank rank;  // of h, normalised by k
  double z_norm = 0;   // mean ||z|| over the rows (NaN without rows)
  double h_norm = 0;   // mean ||h||
};
FeatureDiagnostics diagnose(const Evaluation& e);

class Evaluator {
 public:
  using Policy = std::function<void(const Tensor& obs, PolicyStep& out)>;  // obs (E, O)
  // Sees every step t: the policy's output (its actions as the envs get them) and which envs'
  // episodes are still running (1) rather than ended and reset (0).
  using Observer =
      std::function<void(int t, const PolicyStep& step, std::span<const uint8_t> running)>;

  explicit Evaluator(const RunConfig& c);
  // Evaluation number evaluation_index of a run: run_seeded(kEvalSeed + evaluation_index).
  Evaluation run(uint64_t evaluation_index, const Policy& policy) {
    return run_seeded(kEvalSeed + evaluation_index, policy);
  }
  // The E episodes from reset(seed), and Rng(seed, Rng::kStreamAgent) for test_epsilon.
  Evaluation run_seeded(uint64_t seed, const Policy& policy, const Observer& observe = {});

 private:
  envs::VectorEnv envs_;
  double test_epsilon_;
  Tensor obs_;  // (E, O)
  PolicyStep step_;
};

// The env factory of a run's config: envs::make with its options.
envs::VectorEnv::Factory env_factory(const RunConfig& c);

}  // namespace orthorl::rl
