#include <doctest/doctest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <new>
#include <stdexcept>
#include <thread>
#include <vector>

#include "countdown_env.hpp"
#include "envs/classic/cartpole.hpp"
#include "envs/classic/pendulum.hpp"
#include "envs/registry.hpp"
#include "envs/vector_env.hpp"
#include "tensor/archive.hpp"
#include "tensor/error.hpp"
#include "tensor/rng.hpp"

using orthorl::Archive;
using orthorl::Rng;
using orthorl::RunError;
using orthorl::envs::CartPole;
using orthorl::envs::EnvOptions;
using orthorl::envs::EnvPtr;
using orthorl::envs::Pendulum;
using orthorl::envs::VectorEnv;
using orthorl::test::CountdownEnv;

// Count heap allocations through operator new, to show that a vector step makes none.
namespace {
std::atomic<long> g_allocations{0};
}  // namespace
// None of the three inlined: GCC would see malloc() and free() at the call sites and warn that
// they do not match new and delete.
[[gnu::noinline]] void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
[[gnu::noinline]] void operator delete(void* p) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace {
EnvPtr make_cartpole() { return std::make_unique<CartPole>(); }
EnvPtr make_pendulum() { return std::make_unique<Pendulum>(); }
// Vector envs built with this step every copy in parallel, whatever a step costs.
constexpr std::chrono::nanoseconds kAlways{0};

// A CountdownEnv that remembers the thread of its last step and takes at least `delay` a step.
class TimedCountdown : public CountdownEnv {
 public:
  explicit TimedCountdown(std::chrono::microseconds delay) : delay_(delay) {}
  orthorl::envs::StepResult step(orthorl::envs::ActionView a, std::span<float> obs) override {
    stepped_on = std::this_thread::get_id();
    if (delay_.count() > 0) std::this_thread::sleep_for(delay_);
    return CountdownEnv::step(a, obs);
  }
  std::thread::id stepped_on;

 private:
  std::chrono::microseconds delay_;
};

// Every output of one step, as bytes.
std::vector<unsigned char> outputs(const VectorEnv& v) {
  std::vector<unsigned char> out;
  auto add = [&out](const void* p, size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    out.insert(out.end(), b, b + n);
  };
  add(v.obs().data(), v.obs().size_bytes());
  add(v.final_obs().data(), v.final_obs().size_bytes());
  add(v.rewards().data(), v.rewards().size_bytes());
  add(v.terminated().data(), v.terminated().size_bytes());
  add(v.truncated().data(), v.truncated().size_bytes());
  add(v.episode_return().data(), v.episode_return().size_bytes());
  add(v.episode_length().data(), v.episode_length().size_bytes());
  return out;
}
// n random torques per copy in [-3, 3], so that some are clipped.
std::vector<float> torques(Rng& rng, int n) {
  std::vector<float> u = std::vector<float>(size_t(n));
  for (float& x : u) x = float(rng.uniform(-3, 3));
  return u;
}

// Steps of random actions (indices or Box floats, from a stream of its own) and every output of
// them, as bytes.
std::vector<unsigned char> record(VectorEnv& v, uint64_t seed, int steps) {
  Rng rng(seed, Rng::kStreamAgent);
  const orthorl::envs::Space& space = v.action_space();
  std::vector<int> a(size_t(v.num_envs()));
  std::vector<float> box(size_t(v.num_envs()) * v.action_size());
  std::vector<unsigned char> out;
  for (int t = 0; t < steps; ++t) {
    if (space.kind == orthorl::envs::Space::Kind::kDiscrete) {
      for (int& x : a) x = int(rng.integer(uint64_t(space.n)));
      v.step(a);
    } else {
      for (size_t i = 0; i < size_t(v.num_envs()); ++i)
        space.sample(rng, std::span<float>(box).subspan(i * v.action_size(), v.action_size()));
      v.step(box);
    }
    const std::vector<unsigned char> o = outputs(v);
    out.insert(out.end(), o.begin(), o.end());
  }
  return out;
}
}  // namespace

TEST_CASE("vector env copy i is reset with the seed Rng(s, kStreamEnv + i).next()") {
  VectorEnv v(3, make_cartpole, 1);
  v.reset(42);
  for (int i = 0; i < 3; ++i) {
    CartPole single;
    std::vector<float> obs(4);
    single.reset(Rng(42, Rng::kStreamEnv + i).next(), obs);
    CHECK(std::memcmp(obs.data(), v.obs().data() + 4 * i, 4 * sizeof(float)) == 0);
  }
  CHECK(std::memcmp(v.obs().data(), v.obs().data() + 4, 4 * sizeof(float)) != 0);
}

TEST_CASE("an ended copy reports its last step and is reset within the same step") {
  VectorEnv v(
      4, [] { return std::make_unique<CountdownEnv>(6); }, 1);
  v.reset(9);
  std::vector<int> lengths, steps(4, 0), episodes_ended(4, 0);
  for (int i = 0; i < 4; ++i) lengths.push_back(dynamic_cast<CountdownEnv&>(v.env(i)).length());
  std::vector<int> actions(4, 0);
  for (int t = 1; t <= 20; ++t) {
    std::vector<float> tags(4);
    for (int i = 0; i < 4; ++i) tags[i] = v.obs()[2 * i + 1];
    v.step(actions);
    for (int i = 0; i < 4; ++i) {
      CAPTURE(i);
      CAPTURE(t);
      const auto& env = dynamic_cast<CountdownEnv&>(v.env(i));
      const bool ends = ++steps[i] == lengths[i];
      CHECK(v.done(i) == ends);
      CHECK(bool(v.terminated()[i]) == ends);
      CHECK_FALSE(v.truncated()[i]);
      CHECK(v.rewards()[i] == double(steps[i]));
      if (ends) {
        // final_obs is the ended episode's last observation; obs is the new episode's first.
        CHECK(v.final_obs()[2 * i] == 0.0f);
        CHECK(v.final_obs()[2 * i + 1] == tags[i]);
        CHECK(v.obs()[2 * i] == float(env.length()));
        CHECK(v.obs()[2 * i + 1] == env.tag());
        CHECK(v.episode_length()[i] == lengths[i]);
        CHECK(v.episode_return()[i] == lengths[i] * (lengths[i] + 1) / 2.0);
        lengths[i] = env.length();
        steps[i] = 0;
        ++episodes_ended[i];
      } else {
        CHECK(std::memcmp(v.final_obs().data() + 2 * i, v.obs().data() + 2 * i, 8) == 0);
      }
    }
  }
  for (int i = 0; i < 4; ++i) CHECK(episodes_ended[i] >= 3);
}

TEST_CASE("a truncated copy keeps its final observation for bootstrapping (CartPole at step 500)") {
  VectorEnv v(2, make_cartpole, 1);
  v.reset(1);
  // Copy 0 sits by the wall and crosses it; copy 1 is pushed to the 500-step limit.
  std::vector<double> s0 = {2.39, 1.0, 0.0, 0.0};
  v.env(0).set_state(s0);
  std::vector<int> actions = {1, 0};
  v.step(actions);
  CHECK(v.terminated()[0]);
  CHECK_FALSE(v.truncated()[0]);
  CHECK(v.final_obs()[0] == float(2.39 + 0.02 * 1.0));
  CHECK(std::abs(v.obs()[0]) < 0.05f);
  CHECK(v.episode_length()[0] == 1);
  CHECK(v.episode_return()[0] == 1.0);
  for (int t = 2; t <= 500; ++t) {
    v.env(1).set_state(std::vector<double>{0.0, 0.0, 0.0, 0.0});
    v.env(0).set_state(std::vector<double>{0.0, 0.0, 0.0, 0.0});
    v.step(actions);
  }
  CHECK(v.truncated()[1]);
  CHECK_FALSE(v.terminated()[1]);
  // The final observation is what the 500th step produced; obs is the next episode's first.
  CartPole single;
  std::vector<float> last(4);
  single.reset(0, last);
  single.set_state(std::vector<double>{0.0, 0.0, 0.0, 0.0});
  single.step(0, last);
  CHECK(std::memcmp(v.final_obs().data() + 4, last.data(), 4 * sizeof(float)) == 0);
  CHECK(std::memcmp(v.obs().data() + 4, last.data(), 4 * sizeof(float)) != 0);
  CHECK(std::abs(v.obs()[4]) < 0.05f);
  CHECK(v.episode_length()[1] == 500);
  CHECK(v.episode_return()[1] == 500.0);
  // Copy 0 restarted after its first step and has run 499 steps of its second episode.
  CHECK_FALSE(v.done(0));
  CHECK(v.episode_length()[0] == 1);
}

TEST_CASE("vector env results are the same bytes on one, two and three threads") {
  // two_inline: two threads at the default threshold, so every CartPole step runs inline.
  VectorEnv one(16, make_cartpole, 1), two(16, make_cartpole, 2, kAlways),
      three(16, make_cartpole, 3, kAlways), two_inline(16, make_cartpole, 2);
  one.reset(5);
  two.reset(5);
  three.reset(5);
  two_inline.reset(5);
  Rng actions(5, Rng::kStreamAgent);
  std::vector<int> a(16);
  int episodes = 0;
  for (int t = 0; t < 400; ++t) {
    for (int& x : a) x = int(actions.integer(2));
    one.step(a);
    two.step(a);
    three.step(a);
    two_inline.step(a);
    REQUIRE(outputs(one) == outputs(two));
    REQUIRE(outputs(one) == outputs(three));
    REQUIRE(outputs(one) == outputs(two_inline));
    for (int i = 0; i < 16; ++i) episodes += one.done(i);
  }
  CHECK(episodes > 100);
}

TEST_CASE("vector env steps inline while a step is light and in parallel once it is heavy") {
  // Copies 0 and 1 are block 0 (the caller's), copies 2 and 3 block 1.
  const auto stepped_on = [](VectorEnv& v, int i) {
    return static_cast<TimedCountdown&>(v.env(i)).stepped_on;
  };
  const auto make = [](std::chrono::microseconds delay) {
    return [delay]() -> EnvPtr { return std::make_unique<TimedCountdown>(delay); };
  };
  const std::vector<int> a(4, 0);
  const std::thread::id here = std::this_thread::get_id();
  // Light copies stay on the caller, step after step.
  VectorEnv light(4, make(std::chrono::microseconds(0)), 2);
  light.reset(0);
  for (int t = 0; t < 20; ++t) light.step(a);
  for (int i = 0; i < 4; ++i) CHECK(stepped_on(light, i) == here);
  // Heavy copies (4 x 50 us > kParallelAbove): the first kHeavyStepsToSplit steps run inline and
  // measure, the next ones run block 1 on the other thread.
  VectorEnv heavy(4, make(std::chrono::microseconds(50)), 2);
  heavy.reset(0);
  for (int t = 0; t < VectorEnv::kHeavyStepsToSplit; ++t) {
    heavy.step(a);
    CHECK(stepped_on(heavy, 3) == here);
  }
  heavy.step(a);
  CHECK(stepped_on(heavy, 0) == here);
  CHECK(stepped_on(heavy, 1) == here);
  CHECK(stepped_on(heavy, 2) != here);
  CHECK(stepped_on(heavy, 3) != here);
  // One thread: always the caller.
  VectorEnv one(4, make(std::chrono::microseconds(50)), 1);
  one.reset(0);
  for (int t = 0; t < 3; ++t) one.step(a);
  for (int i = 0; i < 4; ++i) CHECK(stepped_on(one, i) == here);
}

TEST_CASE("a vector env step allocates nothing on the heap") {
  VectorEnv v(8, make_cartpole, 2, kAlways);
  v.reset(3);
  std::vector<int> a(8, 1);
  for (int t = 0; t < 50; ++t) v.step(a);
  const long before = g_allocations.load();
  for (int t = 0; t < 2000; ++t) {
    a[t % 8] ^= 1;
    v.step(a);
  }
  CHECK(g_allocations.load() == before);
}

TEST_CASE("vector env refuses bad actions before stepping and rethrows a copy's error") {
  VectorEnv v(3, make_cartpole, 2, kAlways);
  std::vector<int> a = {0, 1, 0};
  CHECK_THROWS_AS(v.step(a), std::logic_error);
  v.reset(0);
  const std::vector<float> before(v.obs().begin(), v.obs().end());
  CHECK_THROWS_WITH_AS(v.step(std::vector<int>{0, 1}),
                       "VectorEnv: got 2 actions, expected one per copy (3)",
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(v.step(std::vector<int>{0, 2, 0}),
                       "VectorEnv: action 2 for copy 1 is outside Discrete(2)",
                       std::invalid_argument);
  CHECK(std::vector<float>(v.obs().begin(), v.obs().end()) == before);
  // A copy whose state diverges throws inside the parallel loop; the error reaches the caller.
  v.env(2).set_state(std::vector<double>{0, 0, 0, 1e200});
  CHECK_THROWS_AS(v.step(a), std::invalid_argument);
  CHECK_THROWS_AS(VectorEnv(0, make_cartpole), std::invalid_argument);
}

TEST_CASE("vector env makes its copies in order and stops at a factory's first failure") {
  std::vector<const orthorl::envs::Env*> made;
  const auto factory = [&]() -> EnvPtr {
    EnvPtr e = make_cartpole();
    made.push_back(e.get());
    return e;
  };
  VectorEnv v(5, factory, 2);
  REQUIRE(made.size() == 5);
  for (int i = 0; i < 5; ++i) CHECK(&v.env(i) == made[size_t(i)]);
  int calls = 0;
  const auto failing = [&calls]() -> EnvPtr {
    if (++calls == 2) throw std::runtime_error("factory failed on copy 1");
    return make_cartpole();
  };
  CHECK_THROWS_WITH_AS(VectorEnv(5, failing, 3), "factory failed on copy 1", std::runtime_error);
  CHECK(calls == 2);
}

TEST_CASE("vector env Box actions: copy i steps with row i, the same bytes at 1, 2 and 3 threads") {
  VectorEnv one(7, make_pendulum, 1), two(7, make_pendulum, 2, kAlways),
      three(7, make_pendulum, 3, kAlways);
  REQUIRE(one.action_size() == 1);
  one.reset(5);
  two.reset(5);
  three.reset(5);
  // The copies against single Pendulums seeded by the vector env's rule, stepped alike.
  std::vector<Pendulum> single(7);
  std::vector<float> obs(3);
  for (int i = 0; i < 7; ++i) single[size_t(i)].reset(Rng(5, Rng::kStreamEnv + i).next(), obs);
  Rng rng(5, Rng::kStreamAgent);
  int ended = 0;
  for (int t = 1; t <= 450; ++t) {
    const std::vector<float> u = torques(rng, 7);
    one.step(u);
    two.step(u);
    three.step(u);
    REQUIRE(outputs(one) == outputs(two));
    REQUIRE(outputs(one) == outputs(three));
    for (int i = 0; i < 7; ++i) {
      const auto r = single[size_t(i)].step(std::span<const float>(u).subspan(size_t(i), 1), obs);
      REQUIRE(std::memcmp(one.final_obs().data() + 3 * i, obs.data(), sizeof(float) * 3) == 0);
      REQUIRE(one.rewards()[i] == r.reward);
      REQUIRE(bool(one.truncated()[i]) == r.truncated);
      if (r.done()) single[size_t(i)].reset(std::nullopt, obs);
      REQUIRE(std::memcmp(one.obs().data() + 3 * i, obs.data(), sizeof(float) * 3) == 0);
    }
    ended += one.done(0);
  }
  CHECK(ended == 2);  // truncated on steps 200 and 400
}

TEST_CASE("a truncated Pendulum copy autoresets in the step and keeps its final observation") {
  VectorEnv v(2, make_pendulum, 2);
  v.reset(3);
  Rng rng(3, Rng::kStreamAgent);
  double returns[2] = {0, 0};
  for (int t = 1; t <= 200; ++t) {
    v.step(torques(rng, 2));
    for (int i = 0; i < 2; ++i) returns[i] += v.rewards()[i];
    if (t < 200) REQUIRE_FALSE(v.done(0));
  }
  for (int i = 0; i < 2; ++i) {
    CHECK(v.truncated()[i]);
    CHECK_FALSE(v.terminated()[i]);
    CHECK(v.episode_length()[i] == 200);
    CHECK(v.episode_return()[i] == returns[i]);
    CHECK(std::memcmp(v.final_obs().data() + 3 * i, v.obs().data() + 3 * i, 12) != 0);
  }
  v.step(torques(rng, 2));
  CHECK_FALSE(v.done(0));
}

TEST_CASE("a vector env step with Box actions allocates nothing on the heap") {
  VectorEnv v(8, make_pendulum, 2);
  v.reset(3);
  std::vector<float> u(8, 0.5f);
  for (int t = 0; t < 50; ++t) v.step(u);
  const long before = g_allocations.load();
  for (int t = 0; t < 2000; ++t) {
    u[size_t(t % 8)] = -u[size_t(t % 8)];
    v.step(u);
  }
  CHECK(g_allocations.load() == before);
}

TEST_CASE("vector env refuses bad Box actions and actions of the other kind before stepping") {
  VectorEnv v(3, make_pendulum, 2);
  CHECK_THROWS_AS(v.step(std::vector<float>(3, 0.0f)), std::logic_error);
  v.reset(0);
  const std::vector<float> before(v.obs().begin(), v.obs().end());
  CHECK_THROWS_WITH_AS(v.step(std::vector<float>(2, 0.0f)),
                       "VectorEnv: got 2 floats, expected 3 copies x 1 for Box(1,) float32",
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(v.step(std::vector<float>{0, std::nanf(""), 0}),
                       "VectorEnv: copy 1: action element 0 = nan is not finite; bounds [-2, 2]",
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(v.step(std::vector<int>{0, 0, 0}),
                       "VectorEnv: index actions for Box(1,) float32; step with 1 floats per copy",
                       std::invalid_argument);
  CHECK(std::vector<float>(v.obs().begin(), v.obs().end()) == before);
  // A torque beyond the bounds is each copy's to clip (Pendulum does).
  CHECK_NOTHROW(v.step(std::vector<float>{5, -5, 0}));
  VectorEnv d(2, make_cartpole, 1);
  d.reset(0);
  CHECK_THROWS_WITH_AS(d.step(std::vector<float>{0, 0}),
                       "VectorEnv: float actions for Discrete(2); step with one index per copy",
                       std::invalid_argument);
}

TEST_CASE("a restored vector env continues with the same bytes: classic control and MinAtar") {
  for (const std::string& id : orthorl::envs::registered_ids()) {
    CAPTURE(id);
    const auto factory = [&id] { return orthorl::envs::make(id); };
    VectorEnv v(4, factory, 2);
    v.reset(8);
    record(v, 1, 250);
    const std::string snap = v.snapshot();
    const std::vector<unsigned char> original = record(v, 2, 300);
    // Into a fresh vector env of the same envs, and into the original, which has moved on.
    VectorEnv w(4, factory, 1);
    w.restore(snap);
    CHECK(w.snapshot() == snap);
    CHECK(record(w, 2, 300) == original);
    v.restore(snap);
    CHECK(record(v, 2, 300) == original);
  }
}

TEST_CASE("a vector env archives as one field among others of a bigger checkpoint") {
  VectorEnv v(3, make_pendulum, 1), w(3, make_pendulum, 1);
  v.reset(2);
  record(v, 2, 30);
  Archive out = Archive::writer();
  out("steps", 30);
  out("envs", v);
  out("after", 1.5);
  Archive in = Archive::reader(out.bytes(), "checkpoint");
  int steps = 0;
  double after = 0;
  in("steps", steps)("envs", w)("after", after);
  in.expect_end();
  CHECK(steps == 30);
  CHECK(after == 1.5);
  CHECK(w.snapshot() == v.snapshot());
}

TEST_CASE("a truncated, flipped or foreign vector env snapshot is refused and changes nothing") {
  VectorEnv v(3, make_cartpole, 1), four(4, make_cartpole, 1), pendulums(3, make_pendulum, 1);
  v.reset(4);
  four.reset(4);
  pendulums.reset(4);
  record(v, 4, 20);
  const std::string before = v.snapshot();
  const std::string snap = [] {
    VectorEnv other(3, make_cartpole, 1);
    other.reset(5);
    return other.snapshot();
  }();
  CHECK_THROWS_WITH_AS(v.restore(snap.substr(0, snap.size() / 2)),
                       doctest::Contains("truncated or padded"), RunError);
  std::string flipped = snap;
  flipped[snap.size() / 2] ^= 4;
  CHECK_THROWS_WITH_AS(v.restore(flipped), doctest::Contains("checksum mismatch"), RunError);
  CHECK_THROWS_WITH_AS(v.restore(four.snapshot()),
                       "VectorEnv snapshot: field 'num_envs': the checkpoint has 4, this env has 3",
                       RunError);
  CHECK_THROWS_WITH_AS(v.restore(pendulums.snapshot()),
                       "VectorEnv snapshot: field 'obs_size': the checkpoint has 3, this env has 4",
                       RunError);
  CHECK(v.snapshot() == before);
  // Copies without checkpoints say so.
  VectorEnv countdown(
      2, [] { return std::make_unique<CountdownEnv>(); }, 1);
  CHECK_THROWS_AS(countdown.snapshot(), std::invalid_argument);
}

TEST_CASE("a vector env restore that fails part-way puts every copy back as it was") {
  // Copy 2 of the source has other options than the target's: copies 0 and 1 restore, copy 2
  // refuses its part, and the copies already restored roll back.
  const auto breakout = [](const char* sticky) {
    return orthorl::envs::make("Breakout-MinAtar",
                               EnvOptions::parse(std::vector<std::string>{sticky}));
  };
  int made = 0;
  VectorEnv source(
      3, [&] { return breakout(made++ == 2 ? "sticky_action_prob=0" : "sticky_action_prob=0.1"); },
      1);
  VectorEnv target(
      3, [&] { return breakout("sticky_action_prob=0.1"); }, 1);
  source.reset(4);
  target.reset(5);
  record(target, 5, 40);
  const std::string before = target.snapshot();
  CHECK_THROWS_WITH_AS(target.restore(source.snapshot()),
                       doctest::Contains("field 'envs/2/sticky_action_prob'"), RunError);
  CHECK(target.snapshot() == before);
  // The same through archive(), as part of a bigger checkpoint.
  Archive out = Archive::writer();
  out("envs", source);
  Archive in = Archive::reader(out.bytes(), "checkpoint");
  CHECK_THROWS_AS(in("envs", target), RunError);
  CHECK(target.snapshot() == before);
}
