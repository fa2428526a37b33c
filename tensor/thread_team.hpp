// ThreadTeam: a fixed team of threads for fine-grained parallel loops over independent items,
// such as one step of every copy in a vector env (a few microseconds of work in all).
//
// Why not `omp parallel for`: libgomp ends every barrier with a futex wake system call, whether
// or not a thread sleeps, and a parallel region has two barriers. On a VM, where a system call
// is slow, an empty two-thread region then costs more than a vector step of 64 CartPole copies
// (bench_envs BM_ForkJoin_openmp). Here the team's threads wait by spinning for a while
// (kSpinRounds pause instructions) and only then sleep, and a run() wakes sleepers only when
// there are any, so a fork and join while the team is busy is two cache-line hand-overs
// (BM_ForkJoin_team), about one round trip between the two cores (BM_RoundTrip): no system call.
//
// Schedule: run(n, f) splits [0, n) into threads() contiguous blocks, block t = [t n / T,
// (t + 1) n / T), as OpenMP's schedule(static); the caller's thread runs block 0. Which thread
// runs an item never changes what it computes, so callers that write each item's result to its
// own slot get the same bytes at any thread count.
//
// f must not throw: an exception escaping f on a team thread would end the program, so a
// caller that can fail catches inside f (VectorEnv keeps one exception per copy). run() is not
// reentrant and is called from one thread at a time.
#pragma once

#include <atomic>
#include <cstdint>
#include <thread>
#include <type_traits>
#include <vector>

namespace orthorl {

class ThreadTeam {
 public:
  // Pause instructions a thread spins before it sleeps: long enough to stay awake between two
  // vector steps of a training loop, about as long as libgomp spins by default.
  static constexpr int kSpinRounds = 1 << 15;

  // threads >= 1: the caller plus threads - 1 team threads, started here.
  explicit ThreadTeam(int threads);
  ~ThreadTeam();
  ThreadTeam(const ThreadTeam&) = delete;
  ThreadTeam& operator=(const ThreadTeam&) = delete;

  int threads() const { return threads_; }
  // The first item of block t of [0, n) on `threads` threads: t n / threads.
  static int block_begin(int t, int threads, int n) { return int(int64_t(t) * n / threads); }

  // f(i) for every i in [0, n), blocks as above; returns when every call has returned.
  template <typename F>
  void run(int n, F&& f) {
    run_ranges(n, [&f](int begin, int end) {
      for (int i = begin; i < end; ++i) f(i);
    });
  }

  // f(begin, end) once per block [begin, end) of [0, n) (possibly empty), for callers that
  // finish a block with work of its own, such as publishing the block's results in one go.
  template <typename F>
  void run_ranges(int n, F&& f) {
    auto call = [](void* ctx, int begin, int end) {
      (*static_cast<std::remove_reference_t<F>*>(ctx))(begin, end);
    };
    run_blocks(n, call, &f);
  }

 private:
  using BlockFn = void (*)(void* ctx, int begin, int end);
  void run_blocks(int n, BlockFn fn, void* ctx);
  void work(int t);  // the loop of team thread t (1 .. threads - 1)

  const int threads_;
  // The job of the current generation, written by run() before it raises the generation, on
  // the generation's cache line so that one transfer hands over both.
  struct alignas(64) Job {
    std::atomic<uint64_t> generation{0};  // one more per run(), and at shutdown
    BlockFn fn = nullptr;
    void* ctx = nullptr;
    int n = 0;
    bool stop = false;
  } job_;
  alignas(64) std::atomic<int> sleepers_{0};       // team threads inside generation.wait
  alignas(64) std::atomic<uint64_t> finished_{0};  // blocks finished by team threads, all runs
  std::vector<std::thread> workers_;
};

}  // namespace orthorl
