// The env interface (envs/env.hpp): spaces, action views, the checkpoint helpers and the
// snapshot wrappers over Env::archive.
#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "countdown_env.hpp"
#include "envs/classic/cartpole.hpp"
#include "envs/env.hpp"
#include "tensor/archive.hpp"
#include "tensor/error.hpp"
#include "tensor/rng.hpp"

using orthorl::Archive;
using orthorl::Rng;
using orthorl::RunError;
using orthorl::envs::ActionView;
using orthorl::envs::CartPole;
using orthorl::envs::Space;

namespace {
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

TEST_CASE("a Box space holds shape-sized vectors inside its bounds, NaN never") {
  const Space box = Space::box({3}, {-1, -1, -8}, {1, 1, 8});
  CHECK(box.kind == Space::Kind::kBox);
  CHECK(box.numel() == 3);
  CHECK(box.contains(std::vector<float>{1, -1, 0}));
  CHECK_FALSE(box.contains(std::vector<float>{0, 0, 8.5f}));
  CHECK_FALSE(box.contains(std::vector<float>{0, kNaN, 0}));
  CHECK_FALSE(box.contains(std::vector<float>{0, 0}));
  CHECK_FALSE(box.contains(0));
  CHECK(Space::box({10, 10, 4}, std::vector<double>(400, 0), std::vector<double>(400, 1), "bool")
            .numel() == 400);
  const Space d = Space::discrete(3);
  CHECK(d.contains(2));
  CHECK_FALSE(d.contains(3));
  CHECK_FALSE(d.contains(std::vector<float>{0}));
}

TEST_CASE("spaces print their shape and dtype, and their bounds compactly when all are equal") {
  CHECK(Space::discrete(2).str() == "Discrete(2)");
  CHECK(Space::discrete(2).bounds_str() == "[0, 1]");
  const Space torque = Space::box({1}, {-2}, {2});
  CHECK(torque.str() == "Box(1,) float32");
  CHECK(torque.bounds_str() == "[-2, 2]");
  const Space grid =
      Space::box({10, 10, 4}, std::vector<double>(400, 0), std::vector<double>(400, 1), "bool");
  CHECK(grid.str() == "Box(10,10,4) bool");
  CHECK(grid.bounds_str() == "[0, 1]");
  // Float32 bounds in their shortest form, infinities as inf.
  const Space cart = Space::box({4}, {-float(4.8), -kInf, -0.41887903f, -kInf},
                                {float(4.8), kInf, 0.41887903f, kInf});
  CHECK(cart.bounds_str() ==
        "low [-4.8, -inf, -0.41887903, -inf], high [4.8, inf, 0.41887903, inf]");
}

TEST_CASE("a Box space refuses an extent <= 0, bounds of another count, NaN and low > high") {
  CHECK_THROWS_WITH_AS(Space::box({2, 0}, {}, {}), "Space::box: extent 0 <= 0",
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(Space::box({2}, {0}, {1, 1}),
                       "Space::box: bounds must have one entry per element", std::invalid_argument);
  CHECK_THROWS_WITH_AS(Space::box({2}, {0, 1}, {1, 0}),
                       "Space::box: bounds of element 1 are [1, 0], not an interval",
                       std::invalid_argument);
  CHECK_THROWS_AS(Space::box({1}, {std::nan("")}, {1}), std::invalid_argument);
  CHECK_NOTHROW(Space::box({1}, {-kInf}, {kInf}));
}

TEST_CASE("an action view holds one index or a Box action's floats") {
  const ActionView index = 3;
  CHECK(index.is_discrete());
  CHECK(index.index() == 3);
  CHECK(index.values().empty());
  CHECK(index.str() == "3");
  const std::vector<float> u = {0.5f, -2.0f};
  const ActionView box = std::span<const float>(u);
  CHECK_FALSE(box.is_discrete());
  CHECK(box.values().data() == u.data());
  CHECK(box.values().size() == 2);
  CHECK(box.str() == "[0.5, -2]");
  // An empty Box action is still a Box action.
  CHECK_FALSE(ActionView(std::span<const float>()).is_discrete());
  static_assert(sizeof(ActionView) == 16, "a view passes in two registers");
}

TEST_CASE("a space names why an action is not one of its own: kind, range, size, NaN, bounds") {
  const Space d = Space::discrete(2);
  CHECK(d.refusal(1).empty());
  CHECK(d.refusal(2) == "action 2 is outside Discrete(2)");
  const std::vector<float> half = {0.5f};
  CHECK(d.refusal(std::span<const float>(half)) ==
        "a Box action [0.5] for Discrete(2); expected an index");

  const Space box = Space::box({2}, {-2, -1}, {2, 1});
  const auto refusal = [&](std::vector<float> v, bool bounds = true) {
    return box.refusal(std::span<const float>(v), bounds);
  };
  CHECK(refusal({2, -1}).empty());
  CHECK(box.refusal(0) == "a Discrete action 0 for Box(2,) float32; expected 2 floats");
  CHECK(refusal({0}) == "an action of 1 floats for Box(2,) float32; expected 2");
  CHECK(refusal({0, 0, 0}) == "an action of 3 floats for Box(2,) float32; expected 2");
  CHECK(refusal({0, 1.5f}) == "action element 1 = 1.5 is outside [-1, 1]");
  CHECK(refusal({0, kNaN}) == "action element 1 = nan is not finite; bounds [-1, 1]");
  CHECK(refusal({std::numeric_limits<float>::infinity(), 0}) ==
        "action element 0 = inf is not finite; bounds [-2, 2]");
  // Without the bounds check only size and finiteness count.
  CHECK(refusal({5, -7}, false).empty());
  CHECK_FALSE(refusal({kNaN, 0}, false).empty());
}

TEST_CASE("a sampled action is uniform inside the space: integer(n) or uniform(low, high)") {
  Rng a(4), b(4);
  std::vector<float> buf(2);
  const Space d = Space::discrete(5);
  for (int i = 0; i < 100; ++i) CHECK(d.sample(a, buf).index() == int(b.integer(5)));
  const Space box = Space::box({2}, {-2, 0}, {2, 0.5});
  double sum0 = 0;
  for (int i = 0; i < 4000; ++i) {
    const ActionView v = box.sample(a, buf);
    REQUIRE(box.contains(v.values()));
    sum0 += v.values()[0];
  }
  CHECK(std::abs(sum0 / 4000) < 0.1);
  CHECK_THROWS_AS(Space::box({1}, {-kInf}, {0}).sample(a, buf), std::invalid_argument);
  CHECK_THROWS_AS(box.sample(a, std::span<float>(buf).first(1)), std::invalid_argument);
}

TEST_CASE("an env without checkpoints says so; snapshot and restore wrap archive()") {
  orthorl::test::CountdownEnv countdown;
  CHECK_THROWS_WITH_AS(countdown.snapshot(),
                       "Countdown: this environment does not support checkpoints",
                       std::invalid_argument);
  // The wrappers: a snapshot is an archive of the env's fields.
  CartPole env;
  std::vector<float> obs(4);
  env.reset(3, obs);
  Archive w = Archive::writer();
  env.archive(w);
  CHECK(env.snapshot() == w.bytes());
  CartPole copy;
  Archive r = Archive::reader(env.snapshot(), "test");
  copy.archive(r);
  r.expect_end();
  CHECK(copy.state() == env.state());
}

TEST_CASE("a restore that finds fields after the env's puts the env back as it was") {
  CartPole a, b;
  std::vector<float> obs(4);
  a.reset(1, obs);
  b.reset(2, obs);
  Archive w = Archive::writer();
  a.archive(w);
  w("extra", 1);
  const std::vector<double> before = b.state();
  CHECK_THROWS_WITH_AS(b.restore(w.bytes()),
                       doctest::Contains("bytes are left after the last field"), RunError);
  CHECK(b.state() == before);
  CHECK(b.snapshot() != a.snapshot());
}

TEST_CASE("archive_constant writes a value and refuses another on reading, naming both") {
  Archive w = Archive::writer();
  orthorl::envs::archive_constant(w, "id", std::string("CartPole-v1"));
  orthorl::envs::archive_constant(w, "p", 0.25);
  orthorl::envs::archive_constant(w, "n", 3);
  orthorl::envs::archive_constant(w, "on", true);
  const auto read = [&](std::string id, double p, int n, bool on) {
    Archive r = Archive::reader(w.bytes(), "test");
    orthorl::envs::archive_constant(r, "id", id);
    orthorl::envs::archive_constant(r, "p", p);
    orthorl::envs::archive_constant(r, "n", n);
    orthorl::envs::archive_constant(r, "on", on);
    r.expect_end();
  };
  CHECK_NOTHROW(read("CartPole-v1", 0.25, 3, true));
  CHECK_THROWS_WITH_AS(read("Acrobot-v1", 0.25, 3, true),
                       "test: field 'id': the checkpoint has CartPole-v1, this env has Acrobot-v1",
                       RunError);
  CHECK_THROWS_WITH_AS(read("CartPole-v1", 0.5, 3, true),
                       "test: field 'p': the checkpoint has 0.25, this env has 0.5", RunError);
  CHECK_THROWS_WITH_AS(read("CartPole-v1", 0.25, 4, true),
                       "test: field 'n': the checkpoint has 3, this env has 4", RunError);
  CHECK_THROWS_WITH_AS(read("CartPole-v1", 0.25, 3, false),
                       "test: field 'on': the checkpoint has on, this env has off", RunError);
}
