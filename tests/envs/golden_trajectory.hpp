// Golden trajectories from the reference implementations (tests/data/gymnasium_*_v1_sample.jsonl):
// from each case's initial state and actions, every step must give the reference's state (to
// 1e-12, expected exact), its float32 observation exactly, the same reward and flags, and the
// episode must end on the same step for the same reason.
#pragma once

#include <doctest/doctest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "envs/env.hpp"

namespace orthorl::test {

constexpr double kStateTolerance = 1e-12;  // the per-step bound; exact is expected

// The cases of a reference file, without its header line.
inline std::vector<nlohmann::json> load_golden_cases(const std::string& file) {
  std::ifstream in(std::string(ORTHORL_TEST_DATA) + "/" + file);
  REQUIRE_MESSAGE(in.good(), "cannot open tests/data/" << file);
  std::vector<nlohmann::json> cases;
  for (std::string line; std::getline(in, line);) {
    if (line.empty()) continue;
    nlohmann::json j = nlohmann::json::parse(line);
    if (!j.contains("header")) cases.push_back(std::move(j));
  }
  return cases;
}

// "terminated", "truncated", "terminated+truncated" or "actions_exhausted", as in the files.
inline std::string end_reason(const envs::StepResult& r, bool ended) {
  if (!ended) return "actions_exhausted";
  if (r.terminated && r.truncated) return "terminated+truncated";
  return r.terminated ? "terminated" : "truncated";
}

// Replay one case; returns the number of steps whose state matched bit for bit.
inline int replay_golden_case(envs::Env& env, const nlohmann::json& c) {
  const auto initial = c["initial_state"].get<std::vector<double>>();
  const auto actions = c["actions"].get<std::vector<int>>();
  const int num_steps = c["num_steps"].get<int>();
  std::vector<float> obs(env.observation_space().numel());
  env.reset(0, obs);
  env.set_state(initial);
  int exact = 0;
  envs::StepResult r;
  int t = 0;
  for (; t < int(actions.size()) && !r.done(); ++t) {
    REQUIRE_MESSAGE(t < num_steps, "episode still running after the reference's last step");
    r = env.step(actions[t], obs);
    const auto want_state = c["state"][t].get<std::vector<double>>();
    const auto want_obs = c["obs"][t].get<std::vector<double>>();
    const std::vector<double> state = env.state();
    REQUIRE(state.size() == want_state.size());
    bool same = true;
    for (size_t i = 0; i < state.size(); ++i) {
      REQUIRE_MESSAGE(
          std::abs(state[i] - want_state[i]) <= kStateTolerance,
          "step " << t << " state[" << i << "] = " << state[i] << ", reference " << want_state[i]);
      same &= state[i] == want_state[i];
    }
    exact += same;
    REQUIRE(obs.size() == want_obs.size());
    for (size_t i = 0; i < obs.size(); ++i)
      CHECK_MESSAGE(double(obs[i]) == want_obs[i], "step " << t << " obs[" << i << "]");
    CHECK(r.reward == c["reward"][t].get<double>());
    CHECK(r.terminated == c["terminated"][t].get<bool>());
    CHECK(r.truncated == c["truncated"][t].get<bool>());
  }
  CHECK(t == num_steps);
  CHECK(end_reason(r, r.done()) == c["end_reason"].get<std::string>());
  return exact;
}

}  // namespace orthorl::test
