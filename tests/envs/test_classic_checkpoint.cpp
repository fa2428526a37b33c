// Checkpoints of the classic control envs (envs/classic/classic_checkpoint.hpp): a restored env
// continues bit for bit (also tests/envs/test_registry.cpp), and a corrupt, foreign or
// out-of-range snapshot throws RunError and leaves the env as it was.
#include <doctest/doctest.h>

#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "archive_edit.hpp"
#include "envs/classic/acrobot.hpp"
#include "envs/classic/cartpole.hpp"
#include "envs/classic/pendulum.hpp"
#include "envs/registry.hpp"
#include "tensor/error.hpp"

using orthorl::RunError;
using orthorl::envs::Acrobot;
using orthorl::envs::CartPole;
using orthorl::envs::Env;
using orthorl::envs::EnvPtr;
using orthorl::envs::Pendulum;
using orthorl::test::with_field;

namespace {

// Each classic env, reset with seed and stepped n times with its first action.
template <class E>
EnvPtr played(uint64_t seed, int n) {
  auto env = std::make_unique<E>();
  std::vector<float> obs(env->observation_space().numel());
  const std::vector<float> u = {0.5f};
  env->reset(seed, obs);
  for (int t = 0; t < n; ++t) {
    if (env->action_space().kind == orthorl::envs::Space::Kind::kBox) {
      env->step(std::span<const float>(u), obs);
    } else {
      env->step(0, obs);
    }
  }
  return env;
}

std::vector<EnvPtr> all_played(uint64_t seed, int n) {
  std::vector<EnvPtr> envs;
  envs.push_back(played<CartPole>(seed, n));
  envs.push_back(played<Acrobot>(seed, n));
  envs.push_back(played<Pendulum>(seed, n));
  return envs;
}

}  // namespace

TEST_CASE("a classic control snapshot restores the state, stream, step count and flags") {
  for (const EnvPtr& env : all_played(3, 5)) {
    CAPTURE(env->id());
    const EnvPtr target = orthorl::envs::make(env->id());
    std::vector<float> obs(env->observation_space().numel());
    target->reset(4, obs);
    target->restore(env->snapshot());
    CHECK(target->state() == env->state());
    CHECK(target->render() == env->render());
    CHECK(target->snapshot() == env->snapshot());
  }
}

TEST_CASE("a truncated, flipped or foreign classic snapshot is refused with RunError, unchanged") {
  for (const EnvPtr& env : all_played(3, 5)) {
    CAPTURE(env->id());
    const std::string snap = env->snapshot(), before = played<CartPole>(9, 1)->snapshot();
    EnvPtr target = played<CartPole>(9, 1);
    if (env->id() == "CartPole-v1") {
      // Cut and flipped: the archive's own checks.
      CHECK_THROWS_WITH_AS(target->restore(snap.substr(0, snap.size() - 1)),
                           doctest::Contains("truncated or padded"), RunError);
      std::string flipped = snap;
      flipped[snap.size() / 2] ^= 0x10;
      CHECK_THROWS_WITH_AS(target->restore(flipped), doctest::Contains("checksum mismatch"),
                           RunError);
    } else {
      // Another env's: the id comes first.
      const std::string message = "CartPole-v1 snapshot: field 'id': the checkpoint has " +
                                  env->id() + ", this env has CartPole-v1";
      CHECK_THROWS_WITH_AS(target->restore(snap), message.c_str(), RunError);
    }
    CHECK(target->snapshot() == before);
  }
}

TEST_CASE("a classic restore checks each field: finite state, stream, step count and flags") {
  const EnvPtr source = played<CartPole>(3, 5);
  const std::string snap = source->snapshot();
  const EnvPtr target = played<CartPole>(9, 1);
  const std::string before = target->snapshot();
  const auto refused = [&](const std::string& bytes, const char* what) {
    CHECK_THROWS_WITH_AS(target->restore(bytes), doctest::Contains(what), RunError);
    CHECK(target->snapshot() == before);
  };
  refused(with_field(snap, "state", std::numeric_limits<double>::quiet_NaN(), 2),
          "field 'state': theta = nan; a state is finite");
  refused(with_field(snap, "t", 501), "field 't': step 501 is outside [0, 500]");
  refused(with_field(snap, "t", -1), "field 't': step -1 is outside [0, 500]");
  refused(with_field(snap, "t", 500), "field 'ended': step 500 is the time limit");
  refused(with_field(with_field(snap, "started", uint8_t(0)), "ended", uint8_t(0)),
          "field 'started': an env never reset has taken no step");
  refused(with_field(snap, "ended", uint8_t(2)), "field 'ended': a bool byte is 2");
  std::string zero = snap;
  for (size_t i = 0; i < 4; ++i) zero = with_field(zero, "rng/s", uint64_t(0), i);
  refused(zero, "field 'rng': the stream state is all zero");
  // A state in range restores.
  target->restore(with_field(snap, "state", 0.25, 2));
  CHECK(target->state()[2] == 0.25);
}
