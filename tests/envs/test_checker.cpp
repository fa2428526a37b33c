#include <doctest/doctest.h>

#include <string>
#include <vector>

#include "countdown_env.hpp"
#include "envs/checker.hpp"
#include "envs/classic/cartpole.hpp"

using orthorl::envs::check_env;
using orthorl::envs::CheckResult;
using orthorl::test::CountdownEnv;
using orthorl::test::CountdownFaults;

namespace {
// The result of the named check.
CheckResult find(const std::vector<CheckResult>& results, const std::string& name) {
  for (const CheckResult& r : results)
    if (r.name == name) return r;
  FAIL("no check named " << name);
  return {};
}

std::vector<CheckResult> check_countdown(CountdownFaults faults) {
  CountdownEnv env(6, false, faults);
  return check_env(env);
}
}  // namespace

TEST_CASE("the env checker runs its eight named checks and a sound env passes them all") {
  CountdownEnv env;
  const auto results = check_env(env);
  const std::vector<std::string> names = {
      "the spaces are well formed",
      "the same seed gives the same trajectory",
      "different seeds give different trajectories",
      "observations stay inside the observation space",
      "actions outside the action space are refused",
      "a step after the end of an episode is refused",
      "the state round-trips and bad states are refused",
      "render gives a picture",
  };
  REQUIRE(results.size() == names.size());
  for (size_t i = 0; i < names.size(); ++i) {
    CHECK(results[i].name == names[i]);
    CHECK_MESSAGE(results[i].ok, results[i].name << ": " << results[i].detail);
  }
  CHECK(orthorl::envs::all_ok(results));
  // The one check it cannot run is skipped, and says why.
  const CheckResult state = find(results, "the state round-trips and bad states are refused");
  CHECK(state.skipped);
  CHECK(state.detail == "Countdown does not expose its internal state (Env::state(), which "
                        "classic control implements), so there is no state to save, set and "
                        "replay");
  for (const CheckResult& r : results)
    if (r.name != state.name) CHECK_FALSE(r.skipped);
}

TEST_CASE("the env checker catches an env that ignores its seed") {
  const auto results = check_countdown({.ignore_seed = true});
  CHECK_FALSE(find(results, "the same seed gives the same trajectory").ok);
  CHECK_FALSE(orthorl::envs::all_ok(results));
}

TEST_CASE("the env checker catches observations outside the space and names the element") {
  const auto r = find(check_countdown({.obs_out_of_bounds = true}),
                      "observations stay inside the observation space");
  CHECK_FALSE(r.ok);
  CHECK(r.detail.find("element 1 = 2 outside [0, 1]") != std::string::npos);
}

TEST_CASE("the env checker catches a step accepted after the end of an episode") {
  CHECK_FALSE(find(check_countdown({.step_after_end = true}),
                   "a step after the end of an episode is refused")
                  .ok);
}

TEST_CASE("the env checker catches actions outside the space being accepted") {
  CHECK_FALSE(find(check_countdown({.accept_bad_actions = true}),
                   "actions outside the action space are refused")
                  .ok);
}

TEST_CASE("the env checker catches a malformed observation space and stops there") {
  // (Space::box refuses such bounds; a space can still be written by hand.)
  struct BadSpace : CountdownEnv {
    orthorl::envs::Space space = [] {
      orthorl::envs::Space s = orthorl::envs::Space::box({2}, {0, 0}, {1, 1});
      s.low[1] = 1;
      s.high[1] = 0;
      return s;
    }();
    const orthorl::envs::Space& observation_space() const override { return space; }
  } env;
  const auto results = check_env(env);
  REQUIRE(results.size() == 1);
  CHECK_FALSE(results[0].ok);
  CHECK(results[0].detail == "observation bounds at element 1 are [1, 0]");
}

TEST_CASE("the env checker replays CartPole-v1 from a set state") {
  orthorl::envs::CartPole env;
  const auto r = find(check_env(env), "the state round-trips and bad states are refused");
  CHECK(r.ok);
  CHECK(r.detail.find("replayed identically") != std::string::npos);
}
