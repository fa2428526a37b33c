#include "rl/agents/returns.hpp"

#include <string>

#include "tensor/tensor.hpp"

namespace orthorl::rl {

namespace {

void check_sizes(const RolloutValues& in, int steps, int envs, std::span<float> out,
                 const char* op) {
  const size_t tn = size_t(steps) * size_t(envs);
  ORTHORL_CHECK(in.rewards.size() == tn && in.final_values.size() == tn &&
                    in.terminated.size() == tn && in.truncated.size() == tn &&
                    out.size() == tn && in.values.size() == tn + size_t(envs) &&
                    (in.dropped.empty() || in.dropped.size() == tn),
                std::string(op) + ": arrays for T = " + std::to_string(steps) + ", N = " +
                    std::to_string(envs) +
                    " must hold T N elements (dropped T N or none), values (T + 1) N");
}

// v'_t of the file's legend: the value of s_{t+1} after step t (at = t N + i).
float next_value(const RolloutValues& in, size_t at, int envs) {
  if (in.terminated[at]) return 0.0f;
  return in.truncated[at] ? in.final_values[at] : in.values[at + size_t(envs)];
}

}  // namespace

void gae(const RolloutValues& in, int steps, int envs, double gamma, double lambda,
         std::span<float> advantages) {
  check_sizes(in, steps, envs, advantages, "gae");
  const float g = float(gamma), gl = float(gamma * lambda);
  for (int i = 0; i < envs; ++i) {
    float next_advantage = 0;  // A_{t+1}
    for (int t = steps - 1; t >= 0; --t) {
      const size_t at = size_t(t) * envs + i;
      const float delta = in.rewards[at] + g * next_value(in, at, envs) - in.values[at];
      const bool done = in.terminated[at] || in.truncated[at];
      next_advantage = delta + (done ? 0.0f : gl * next_advantage);
      if (!in.dropped.empty() && in.dropped[at]) next_advantage = 0;
      advantages[at] = next_advantage;
    }
  }
}

void lambda_returns(const RolloutValues& in, int steps, int envs, double gamma, double lambda,
                    std::span<float> returns) {
  check_sizes(in, steps, envs, returns, "lambda_returns");
  const float g = float(gamma), l = float(lambda);
  for (int i = 0; i < envs; ++i) {
    float next_return = 0;  // G_{t+1}
    for (int t = steps - 1; t >= 0; --t) {
      const size_t at = size_t(t) * envs + i;
      const float v = next_value(in, at, envs);
      const bool cut = in.terminated[at] || in.truncated[at] || t == steps - 1;
      next_return = in.rewards[at] + g * (cut ? v : (1 - l) * v + l * next_return);
      returns[at] = next_return;
    }
  }
}

}  // namespace orthorl::rl
