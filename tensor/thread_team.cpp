#include "tensor/thread_team.hpp"

#include <stdexcept>
#include <string>

namespace orthorl {

namespace {

inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

}  // namespace

ThreadTeam::ThreadTeam(int threads) : threads_(threads) {
  if (threads < 1)
    throw std::invalid_argument("ThreadTeam: threads must be >= 1, got " + std::to_string(threads));
  workers_.reserve(size_t(threads - 1));
  for (int t = 1; t < threads; ++t) workers_.emplace_back([this, t] { work(t); });
}

ThreadTeam::~ThreadTeam() {
  job_.stop = true;
  job_.generation.fetch_add(1, std::memory_order_seq_cst);
  job_.generation.notify_all();
  for (std::thread& w : workers_) w.join();
}

void ThreadTeam::run_blocks(int n, BlockFn fn, void* ctx) {
  const int team = threads_ - 1;
  if (team == 0) {
    fn(ctx, 0, n);
    return;
  }
  // Publish the job, wake the sleepers if there are any, then run block 0 here.
  job_.fn = fn;
  job_.ctx = ctx;
  job_.n = n;
  const uint64_t g = job_.generation.fetch_add(1, std::memory_order_seq_cst) + 1;
  if (sleepers_.load(std::memory_order_seq_cst) > 0) job_.generation.notify_all();
  fn(ctx, 0, block_begin(1, threads_, n));
  // Join: every team thread has finished one block per generation. Spin, and give the core
  // away when a team thread is slow to finish.
  const uint64_t all = g * uint64_t(team);
  for (int r = 0; finished_.load(std::memory_order_acquire) != all; ++r) {
    if (r < kSpinRounds) {
      cpu_relax();
    } else {
      std::this_thread::yield();
    }
  }
}

void ThreadTeam::work(int t) {
  uint64_t seen = 0;
  for (;;) {
    // Wait for the next generation: spin first, then sleep. The sleeper count is raised before
    // the generation is read again, and run() raises the generation before it reads the count
    // (both sequentially consistent), so a thread never sleeps through a run().
    uint64_t g = job_.generation.load(std::memory_order_acquire);
    for (int r = 0; g == seen && r < kSpinRounds; ++r) {
      cpu_relax();
      g = job_.generation.load(std::memory_order_acquire);
    }
    if (g == seen) {
      sleepers_.fetch_add(1, std::memory_order_seq_cst);
      while ((g = job_.generation.load(std::memory_order_seq_cst)) == seen)
        job_.generation.wait(seen, std::memory_order_seq_cst);
      sleepers_.fetch_sub(1, std::memory_order_relaxed);
    }
    seen = g;
    if (job_.stop) return;
    job_.fn(job_.ctx, block_begin(t, threads_, job_.n), block_begin(t + 1, threads_, job_.n));
    finished_.fetch_add(1, std::memory_order_release);
  }
}

}  // namespace orthorl
