// Heap allocations of steady-state training, counted by replacing the global allocators: the
// DQN update that `orthorl train` runs and bench_dqn_step times, and a whole training iteration.
//
// Every global operator new / new[] (plain, nothrow, aligned) is replaced here and counted; so
// are the C allocators (glibc only), because Eigen's aligned_malloc calls std::malloc directly
// and would otherwise go unseen. Counting happens only while an AllocationCount is alive.
// The replacements serve the whole test_rl executable; outside a count they only forward.
#include <doctest/doctest.h>

#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <new>
#include <utility>
#include <vector>

#include "rl/agents/dqn.hpp"
#include "rl/agents/ppo.hpp"
#include "rl/agents/pqn.hpp"
#include "tensor/gemm.hpp"

namespace {

std::atomic<bool> g_counting{false};
std::atomic<long> g_new_calls{0};       // operator new and new[]
std::atomic<long> g_malloc_calls{0};    // malloc, calloc, realloc and the aligned C allocators
const void* volatile g_sink = nullptr;  // where the self-test's allocations escape to

void note_new() {
  if (g_counting.load(std::memory_order_relaxed))
    g_new_calls.fetch_add(1, std::memory_order_relaxed);
}

[[maybe_unused]] void note_malloc() {
  if (g_counting.load(std::memory_order_relaxed))
    g_malloc_calls.fetch_add(1, std::memory_order_relaxed);
}

// Counts the allocations made during its lifetime (one at a time).
class AllocationCount {
 public:
  AllocationCount() {
    g_new_calls = 0;
    g_malloc_calls = 0;
    g_counting = true;
  }
  ~AllocationCount() { g_counting = false; }
  long new_calls() const { return g_new_calls.load(); }
  long malloc_calls() const { return g_malloc_calls.load(); }
};

// The allocation behind every operator new: glibc's malloc, or aligned_alloc for over-alignment.
void* allocate(std::size_t n, std::size_t align = 0) {
  note_new();
  if (n == 0) n = 1;
  return align > alignof(std::max_align_t)
             ? std::aligned_alloc(align, (n + align - 1) / align * align)
             : std::malloc(n);
}

}  // namespace

// ---- global operator new / delete, every variant ----
void* operator new(std::size_t n) {
  if (void* p = allocate(n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  if (void* p = allocate(n)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t n, const std::nothrow_t&) noexcept { return allocate(n); }
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept { return allocate(n); }
void* operator new(std::size_t n, std::align_val_t a) {
  if (void* p = allocate(n, std::size_t(a))) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n, std::align_val_t a) {
  if (void* p = allocate(n, std::size_t(a))) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return allocate(n, std::size_t(a));
}
void* operator new[](std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return allocate(n, std::size_t(a));
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }

// ---- the C allocators (glibc exports its own under __libc_*; sanitizers bring their own) ----
#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__)
#define ORTHORL_COUNTS_MALLOC 1
extern "C" {
void* __libc_malloc(std::size_t n);
void* __libc_calloc(std::size_t count, std::size_t n);
void* __libc_realloc(void* p, std::size_t n);
void* __libc_memalign(std::size_t align, std::size_t n);
void __libc_free(void* p);

void* malloc(std::size_t n) noexcept {
  note_malloc();
  return __libc_malloc(n);
}
void* calloc(std::size_t count, std::size_t n) noexcept {
  note_malloc();
  return __libc_calloc(count, n);
}
void* realloc(void* p, std::size_t n) noexcept {
  note_malloc();
  return __libc_realloc(p, n);
}
void* memalign(std::size_t align, std::size_t n) noexcept {
  note_malloc();
  return __libc_memalign(align, n);
}
void* aligned_alloc(std::size_t align, std::size_t n) noexcept {
  note_malloc();
  return __libc_memalign(align, n);
}
int posix_memalign(void** out, std::size_t align, std::size_t n) noexcept {
  note_malloc();
  if (align < sizeof(void*) || (align & (align - 1)) != 0) return EINVAL;
  void* p = __libc_memalign(align, n);
  if (!p) return ENOMEM;
  *out = p;
  return 0;
}
void free(void* p) noexcept { __libc_free(p); }
}
#else
#define ORTHORL_COUNTS_MALLOC 0
#endif

using orthorl::Rng;
using orthorl::rl::DqnAgent;
using orthorl::rl::DqnExperiment;
using orthorl::rl::ReplayBuffer;
using orthorl::nn::ProjectionMode;

namespace {

// The cartpole-dqn preset at bottleneck k (mode none: the baseline), learning from step 500.
DqnExperiment cartpole(int k, ProjectionMode mode) {
  DqnExperiment c;
  c.network.projection = mode;
  c.network.k = mode == ProjectionMode::kNone ? c.network.encoder_width : k;
  c.algo.learning_starts = 500;
  return c;
}

// A minibatch of the replay buffer after `steps` env steps of the agent.
ReplayBuffer::Batch sampled_batch(DqnAgent& agent, int64_t steps) {
  while (agent.env_steps() < steps) agent.iterate();
  ReplayBuffer::Batch b;
  Rng rng(4, Rng::kStreamAgent);
  agent.buffer().sample(128, rng, b);
  return b;
}

}  // namespace

TEST_CASE("the counting allocator sees operator new, std::vector and Eigen temporaries") {
  long vector_news = 0, eigen_mallocs = 0;
  {
    AllocationCount count;
    std::vector<float> v(1000);
    g_sink = v.data();  // escapes, so the allocation cannot be elided
    vector_news = count.new_calls();
  }
  CHECK(vector_news == 1);
  {
    Eigen::MatrixXf a = Eigen::MatrixXf::Ones(64, 64);
    AllocationCount count;
    const Eigen::MatrixXf b = a * a;  // storage from Eigen's aligned_malloc, i.e. std::malloc
    g_sink = b.data();
    eigen_mallocs = count.malloc_calls();
    CHECK(b(0, 0) == 64.0f);
  }
  if (ORTHORL_COUNTS_MALLOC) CHECK(eigen_mallocs >= 1);
}

TEST_CASE("a steady-state DQN update (the one training runs) allocates nothing on the heap") {
  for (const auto& [k, mode] : {std::pair{4, ProjectionMode::kFixed},
                                std::pair{1, ProjectionMode::kFixed},
                                std::pair{0, ProjectionMode::kNone}}) {
    CAPTURE(k);
    DqnAgent agent(cartpole(k, mode), 3);
    agent.start(3);
    const ReplayBuffer::Batch batch = sampled_batch(agent, 300);
    DqnAgent fresh(cartpole(k, mode), 3);
    // The first update grows the tape (so the count can fail); a second one finishes warming up.
    long first_allocations = 0;
    {
      AllocationCount count;
      fresh.update(batch);
      first_allocations = count.malloc_calls() + count.new_calls();
    }
    CHECK(first_allocations > 0);
    fresh.update(batch);
    long news = 0, mallocs = 0;
    double loss = 0;
    {
      AllocationCount count;
      loss = fresh.update(batch);
      news = count.new_calls();
      mallocs = count.malloc_calls();
    }
    REQUIRE(std::isfinite(loss));
    CHECK(news == 0);
    CHECK(mallocs == 0);
  }
}

TEST_CASE("a steady-state training iteration (act, store, learn, sync) allocates nothing") {
  DqnAgent agent(cartpole(2, ProjectionMode::kFixed), 5);
  agent.start(5);
  // Past learning_starts, with every buffer at its size and a target sync behind it.
  while (agent.env_steps() < 2000) agent.iterate();
  long news = 0, mallocs = 0;
  {
    AllocationCount count;
    // 1000 env steps: 100 gradient steps, two target syncs, and many episode ends.
    while (agent.env_steps() < 3000) agent.iterate();
    news = count.new_calls();
    mallocs = count.malloc_calls();
  }
  CHECK(news == 0);
  CHECK(mallocs == 0);
}

TEST_CASE("a steady-state PPO iteration (rollout, GAE, every minibatch update) allocates nothing") {
  orthorl::rl::PpoExperiment c = orthorl::rl::ppo_defaults("Breakout-MinAtar");
  c.run.num_envs = 8;
  c.algo.num_steps = 32;
  c.algo.num_minibatches = 4;
  c.network.encoder_width = 64;
  orthorl::rl::PpoAgent agent(c, 5);
  agent.start(5);
  long first = 0;
  {
    AllocationCount count;  // the first iteration grows every buffer (so the count can fail)
    agent.iterate();
    first = count.malloc_calls() + count.new_calls();
  }
  CHECK(first > 0);
  for (int i = 0; i < 3; ++i) agent.iterate();
  long news = 0, mallocs = 0;
  {
    AllocationCount count;
    // Two iterations: 512 env steps with many episode ends, 32 minibatch updates.
    agent.iterate();
    agent.iterate();
    news = count.new_calls();
    mallocs = count.malloc_calls();
  }
  CHECK(news == 0);
  CHECK(mallocs == 0);
}

TEST_CASE("a steady-state PPO iteration at the preset's shapes allocates nothing, at 1 and 2 "
          "threads") {
  // The preset's network and 1024-row minibatches, so the conv's sample chunks and the dense
  // layer's row blocks run, on the caller alone and across an OpenMP team of two.
  for (int threads : {1, 2}) {
    CAPTURE(threads);
    orthorl::rl::PpoExperiment c = orthorl::rl::ppo_defaults("Breakout-MinAtar");
    c.run.num_envs = 16;
    c.algo.num_steps = 64;
    c.algo.num_minibatches = 1;
    c.algo.update_epochs = 1;
    c.run.threads = threads;
    const orthorl::GemmThreadsScope scope(threads);
    orthorl::rl::PpoAgent agent(c, 6);
    agent.start(6);
    for (int i = 0; i < 3; ++i) agent.iterate();
    long news = 0, mallocs = 0;
    {
      AllocationCount count;
      agent.iterate();
      agent.iterate();
      news = count.new_calls();
      mallocs = count.malloc_calls();
    }
    CHECK(news == 0);
    CHECK(mallocs == 0);
  }
}

// Three iterations that grow every buffer, then two counted ones: no operator new, no malloc.
template <typename Agent>
void check_steady_iterations_allocate_nothing(Agent& agent) {
  for (int i = 0; i < 3; ++i) agent.iterate();
  long news = 0, mallocs = 0;
  {
    AllocationCount count;
    agent.iterate();
    agent.iterate();
    news = count.new_calls();
    mallocs = count.malloc_calls();
  }
  CHECK(news == 0);
  CHECK(mallocs == 0);
}

TEST_CASE("a steady-state continuous PPO iteration (Gaussian head, observation normaliser, "
          "MuJoCo) allocates nothing") {
  orthorl::rl::PpoExperiment c = orthorl::rl::ppo_mujoco_defaults("HalfCheetah-v4");
  c.run.num_envs = 4;  // 4 x 20 steps, 4 minibatches of 20 rows
  c.algo.num_minibatches = 4;
  c.algo.update_epochs = 2;
  orthorl::rl::PpoAgent agent(c, 7);
  agent.start(7);
  check_steady_iterations_allocate_nothing(agent);
}

TEST_CASE("a steady-state PQN iteration (rollout, lambda-returns, every minibatch) allocates "
          "nothing") {
  orthorl::rl::PqnExperiment c = orthorl::rl::pqn_defaults("Breakout-MinAtar");
  c.run.num_envs = 8;
  c.algo.num_steps = 32;
  c.algo.num_minibatches = 4;
  c.network.encoder_width = 64;
  orthorl::rl::PqnAgent agent(c, 5);
  agent.start(5);
  check_steady_iterations_allocate_nothing(agent);
}

TEST_CASE("the DQN update lowers its TD loss on a fixed minibatch") {
  DqnExperiment c = cartpole(4, ProjectionMode::kFixed);
  c.algo.lr = 1e-3;
  DqnAgent agent(c, 5);
  agent.start(5);
  const ReplayBuffer::Batch batch = sampled_batch(agent, 300);
  const double first = agent.update(batch);
  double last = first;
  for (int i = 0; i < 50; ++i) last = agent.update(batch);
  CHECK(last < 0.5 * first);
}
