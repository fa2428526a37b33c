// Value manifolds (the paper's Figures 2 and 3): the bottleneck features h along a saved
// agent's evaluation episodes, beside its value estimate and its action at every step.
//
// The episodes are the evaluator's (rl/core/evaluator.hpp): one per test env, run to its end
// with the evaluation policy (greedy for DQN, the mode for PPO). Files written into out_dir,
// each atomically:
//   manifold.csv   episode,t,action,value,h0,...,h<k-1>: one row per step of every episode,
//                  by episode then t; value is the agent's estimate of the state (DQN: max_a Q,
//                  PPO: V), action the one taken there
//   manifold.json  run, algorithm, env, variant, k, env_steps, eval_seed, episodes, and each
//                  episode's return and length
// tools/plot_manifold.py draws them (k = 2: h0 against h1 by value, by action, one episode by
// time; k = 3: two 3-D views by value).
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "rl/core/run.hpp"

namespace orthorl::rl {

struct ManifoldRequest {
  int episodes = 16;             // evaluation episodes, one per test env
  std::optional<uint64_t> seed;  // their reset seed; default: the run's last evaluation's
};

// Collects and writes the manifold of a saved agent; returns manifold.json's content.
// InputError for a continuous-action agent, one without a value estimate, or bad --episodes.
nlohmann::json write_manifold(SavedAgent& saved, const ManifoldRequest& request,
                              const std::string& out_dir);

}  // namespace orthorl::rl
