#include "rl/experiments/manifold.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <vector>

#include "rl/core/run_layout.hpp"
#include "tensor/atomic_file.hpp"
#include "tensor/error.hpp"

namespace orthorl::rl {

namespace {

// One step of one episode.
struct Point {
  int episode = 0, t = 0, action = 0;
  float value = 0;
  std::vector<float> h;  // (k)
};

std::string csv(const std::vector<Point>& points, int k) {
  std::string out = "episode,t,action,value";
  for (int j = 0; j < k; ++j) out += ",h" + std::to_string(j);
  out += "\n";
  char buf[32];
  for (const Point& p : points) {
    out += std::to_string(p.episode) + "," + std::to_string(p.t) + "," + std::to_string(p.action);
    // %.9g round-trips a float.
    std::snprintf(buf, sizeof buf, ",%.9g", double(p.value));
    out += buf;
    for (float x : p.h) {
      std::snprintf(buf, sizeof buf, ",%.9g", double(x));
      out += buf;
    }
    out += "\n";
  }
  return out;
}

}  // namespace

nlohmann::json write_manifold(SavedAgent& saved, const ManifoldRequest& request,
                              const std::string& out_dir) {
  ORTHORL_CHECK_INPUT(request.episodes >= 1 && request.episodes <= 10'000,
                      "manifold: --episodes " + std::to_string(request.episodes) +
                          "; accepted: an integer in [1, 10000]");
  const RunSpec& spec = saved.spec;
  RunConfig config = spec.run;
  config.test_envs = request.episodes;
  Evaluator evaluator(config);
  const uint64_t seed =
      request.seed.value_or(kEvalSeed + uint64_t(std::max<int64_t>(0, saved.evals_done - 1)));
  // Every step of the episodes still running, in (t, env) order; sorted by episode below.
  std::vector<Point> points;
  int k = 0;
  const Evaluation e = evaluator.run_seeded(
      seed, [&](const Tensor& obs, PolicyStep& out) { saved.agent->evaluation_policy(obs, out); },
      [&](int t, const PolicyStep& step, std::span<const uint8_t> running) {
        ORTHORL_CHECK_INPUT(!step.actions.empty(),
                            "manifold: " + spec.run.env + " has continuous actions; accepted: "
                            "an agent with discrete actions (its plots colour by action)");
        ORTHORL_CHECK_INPUT(step.value.size() == step.actions.size(),
                            "manifold: the " + spec.algorithm + " agent gives no value "
                            "estimate; accepted: an agent whose evaluation policy does (DQN, PPO)");
        const Tensor& h = *step.h;
        k = h.cols();
        for (int i = 0; i < int(running.size()); ++i)
          if (running[size_t(i)])
            points.push_back({i, t, step.actions[size_t(i)], step.value[size_t(i)],
                              std::vector<float>(h.data() + int64_t(i) * k,
                                                 h.data() + int64_t(i + 1) * k)});
      });
  std::stable_sort(points.begin(), points.end(),
                   [](const Point& a, const Point& b) { return a.episode < b.episode; });
  const std::string projection = nn::to_string(spec.network.projection);
  nlohmann::json meta = {{"run", saved.run_dir},
                         {"algorithm", spec.algorithm},
                         {"env", spec.run.env},
                         {"variant", variant_name(projection, spec.network.bottleneck_width())},
                         {"projection", projection},
                         {"k", k},
                         {"env_steps", saved.agent->env_steps()},
                         {"eval_seed", seed},
                         {"episodes", request.episodes},
                         {"returns", e.returns},
                         {"lengths", e.lengths}};
  std::filesystem::create_directories(out_dir);
  atomic_write_file(out_dir + "/manifold.csv", csv(points, k));
  atomic_write_file(out_dir + "/manifold.json", meta.dump(1) + "\n");
  return meta;
}

}  // namespace orthorl::rl
