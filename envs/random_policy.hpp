// Episode statistics of the uniform random policy, behind `orthorl env stats` and the tests
// that compare an env with its reference implementation's random-policy figures.
//
// Seeding: the env is reset with `seed` for the first episode and without a seed afterwards
// (continuing its stream); actions are drawn uniformly (Space::sample: an index in [0, n), or
// each element of a Box within its bounds) from Rng(seed, Rng::kStreamAgent), independently of
// the state.
#pragma once

#include <cstdint>

#include "envs/env.hpp"

namespace orthorl::envs {

struct EpisodeStats {
  int episodes = 0;
  double mean_return = 0, std_return = 0, sem_return = 0;  // std: sample (ddof = 1); 0 if n = 1
  double mean_length = 0, std_length = 0, sem_length = 0;  // sem = std / sqrt(n)
  int truncated_episodes = 0;  // episodes that ended by truncation (a time limit or step cap)
};

// Run `episodes` (>= 1) complete episodes of the uniform random policy.
EpisodeStats random_policy_stats(Env& env, int episodes, uint64_t seed);

}  // namespace orthorl::envs
