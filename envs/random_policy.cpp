#include "envs/random_policy.hpp"

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "tensor/rng.hpp"

namespace orthorl::envs {

namespace {
// Mean, sample standard deviation (ddof = 1) and standard error, summed in a fixed order.
void moments(const std::vector<double>& x, double& mean, double& std, double& sem) {
  const double n = double(x.size());
  double sum = 0;
  for (double v : x) sum += v;
  mean = sum / n;
  double ss = 0;
  for (double v : x) ss += (v - mean) * (v - mean);
  std = x.size() > 1 ? std::sqrt(ss / (n - 1)) : 0.0;
  sem = std / std::sqrt(n);
}
}  // namespace

EpisodeStats random_policy_stats(Env& env, int episodes, uint64_t seed) {
  if (episodes < 1)
    throw std::invalid_argument("random_policy_stats: episodes must be >= 1, got " +
                                std::to_string(episodes));
  // Play the episodes, each to its end.
  Rng actions(seed, Rng::kStreamAgent);
  const Space& space = env.action_space();
  std::vector<float> obs(env.observation_space().numel()), box(size_t(space.numel()));
  std::vector<double> returns, lengths;
  EpisodeStats s;
  for (int e = 0; e < episodes; ++e) {
    if (e == 0) {
      env.reset(seed, obs);
    } else {
      env.reset(std::nullopt, obs);
    }
    double ret = 0;
    int len = 0;
    StepResult r;
    while (!r.done()) {
      r = env.step(space.sample(actions, box), obs);
      ret += r.reward;
      ++len;
    }
    returns.push_back(ret);
    lengths.push_back(len);
    s.truncated_episodes += r.truncated;
  }
  // Summarise.
  s.episodes = episodes;
  moments(returns, s.mean_return, s.std_return, s.sem_return);
  moments(lengths, s.mean_length, s.std_length, s.sem_length);
  return s;
}

}  // namespace orthorl::envs
