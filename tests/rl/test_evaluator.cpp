#include <doctest/doctest.h>

#include "rl/core/evaluator.hpp"

using namespace orthorl;
using namespace orthorl::rl;

namespace {

RunConfig test_envs(const std::string& env, int n) {
  RunConfig c;
  c.env = env;
  c.test_envs = n;
  return c;
}

// A policy of fixed actions whose "features" are the observations themselves.
struct FixedPolicy {
  int action = 0;
  float torque = 0;
  Tensor features;
  void operator()(const Tensor& obs, PolicyStep& out) {
    features = obs;
    out.actions.assign(size_t(obs.rows()), action);
    out.box.assign(size_t(obs.rows()), torque);
    out.z = out.h = &features;
  }
};

}  // namespace

TEST_CASE("an evaluation runs one episode per test env and keeps their features") {
  Evaluator eval(test_envs("CartPole-v1", 16));
  FixedPolicy p;
  const Evaluation e = eval.run(0, [&](const Tensor& obs, PolicyStep& out) { p(obs, out); });
  REQUIRE(e.returns.size() == 16);
  for (size_t i = 0; i < 16; ++i) {
    CHECK(e.lengths[i] >= 8);              // always pushing left ends CartPole in 8 to 11 steps
    CHECK(e.returns[i] == e.lengths[i]);   // reward 1 a step
  }
  CHECK(e.z.cols() == 4);
  CHECK(e.z.rows() >= 16);  // step 0 of every episode, then every 10th step of the running ones
  const FeatureDiagnostics d = diagnose(e);
  CHECK(d.rank.k == 4);
  CHECK(d.rank.k_eff >= 1);
  CHECK(d.z_norm > 0);
  CHECK(d.h_norm == d.z_norm);
}

TEST_CASE("evaluation e depends on e alone, so every seed is scored on the same episodes") {
  Evaluator a(test_envs("CartPole-v1", 8)), b(test_envs("CartPole-v1", 8));
  FixedPolicy p;
  auto policy = [&](const Tensor& obs, PolicyStep& out) { p(obs, out); };
  const Evaluation first = a.run(3, policy);
  a.run(4, policy);
  CHECK(b.run(3, policy).z == first.z);
  CHECK(a.run(3, policy).returns == first.returns);
  const Evaluation other = a.run(5, policy);
  CHECK((other.z.rows() != first.z.rows() || other.z != first.z));
}

TEST_CASE("a Box action space is evaluated with the policy's float actions") {
  Evaluator eval(test_envs("Pendulum-v1", 4));
  FixedPolicy p;
  p.torque = 0.5f;
  const Evaluation e = eval.run(0, [&](const Tensor& obs, PolicyStep& out) { p(obs, out); });
  for (int i = 0; i < 4; ++i) {
    CHECK(e.lengths[i] == 200);  // Pendulum's time limit
    CHECK(e.returns[i] < 0);
  }
  CHECK(e.h.cols() == 3);
}
