#include "rl/agents/gae.hpp"

#include <string>

#include "tensor/tensor.hpp"

namespace orthorl::rl {

void gae(const GaeInputs& in, int steps, int envs, double gamma, double lambda,
         std::span<float> advantages) {
  const size_t tn = size_t(steps) * size_t(envs);
  ORTHORL_CHECK(in.rewards.size() == tn && in.final_values.size() == tn &&
                    in.terminated.size() == tn && in.truncated.size() == tn &&
                    advantages.size() == tn && in.values.size() == tn + size_t(envs),
                "gae: arrays for T = " + std::to_string(steps) + ", N = " + std::to_string(envs) +
                    " must hold T N elements, values (T + 1) N");
  const float g = float(gamma), gl = float(gamma * lambda);
  for (int i = 0; i < envs; ++i) {
    float next_advantage = 0;  // A_{t+1}
    for (int t = steps - 1; t >= 0; --t) {
      const size_t at = size_t(t) * envs + i;
      // V(s_{t+1}): none after termination, the final observation's after truncation.
      const float next_value = in.terminated[at]  ? 0.0f
                               : in.truncated[at] ? in.final_values[at]
                                                  : in.values[at + envs];
      const float delta = in.rewards[at] + g * next_value - in.values[at];
      const bool done = in.terminated[at] || in.truncated[at];
      next_advantage = delta + (done ? 0.0f : gl * next_advantage);
      advantages[at] = next_advantage;
    }
  }
}

}  // namespace orthorl::rl
