// ThreadTeam: every item runs exactly once, in the documented blocks, across many back-to-back
// runs (the spinning hand-over) and after the team has gone to sleep (the futex hand-over).
#include <doctest/doctest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <utility>
#include <vector>

#include "tensor/thread_team.hpp"

using orthorl::ThreadTeam;

TEST_CASE("a ThreadTeam runs every item once, block t = [t n / T, (t + 1) n / T) on one thread") {
  for (int threads : {1, 2, 3, 4}) {
    ThreadTeam team(threads);
    CHECK(team.threads() == threads);
    for (int n : {0, 1, 2, 3, 7, 64, 1000}) {
      std::vector<int> count(size_t(n), 0);
      std::vector<std::thread::id> owner(static_cast<size_t>(n));
      team.run(n, [&](int i) {
        ++count[size_t(i)];
        owner[size_t(i)] = std::this_thread::get_id();
      });
      for (int i = 0; i < n; ++i) REQUIRE(count[size_t(i)] == 1);
      // Items of one block share a thread, block 0 is the caller's, other blocks are not.
      for (int t = 0; t < threads; ++t) {
        const int lo = int(int64_t(t) * n / threads), hi = int(int64_t(t + 1) * n / threads);
        for (int i = lo; i < hi; ++i) CHECK(owner[size_t(i)] == owner[size_t(lo)]);
        if (lo < hi) CHECK((owner[size_t(lo)] == std::this_thread::get_id()) == (t == 0));
      }
    }
  }
}

TEST_CASE("a ThreadTeam's run_ranges calls f once per block, with its edges, block 0 here") {
  for (int threads : {1, 2, 3}) {
    ThreadTeam team(threads);
    for (int n : {0, 1, 5, 64}) {
      std::mutex m;
      std::vector<std::pair<int, int>> got;
      std::vector<std::pair<int, int>> mine;  // the calls made on this thread
      const std::thread::id caller = std::this_thread::get_id();
      team.run_ranges(n, [&](int begin, int end) {
        const std::lock_guard<std::mutex> lock(m);
        got.emplace_back(begin, end);
        if (std::this_thread::get_id() == caller) mine.emplace_back(begin, end);
      });
      std::vector<std::pair<int, int>> expected;
      for (int t = 0; t < threads; ++t)
        expected.emplace_back(int(int64_t(t) * n / threads), int(int64_t(t + 1) * n / threads));
      std::sort(got.begin(), got.end());
      CHECK(got == expected);
      REQUIRE(mine.size() == 1);
      CHECK(mine[0] == expected[0]);
    }
  }
}

TEST_CASE("a ThreadTeam hands over 20,000 back-to-back runs and wakes up after sleeping") {
  ThreadTeam team(2);
  std::vector<long> sum(16, 0);
  for (int r = 0; r < 20000; ++r) team.run(16, [&](int i) { sum[size_t(i)] += i + r; });
  const long runs = 20000, triangle = runs * (runs - 1) / 2;
  for (int i = 0; i < 16; ++i) CHECK(sum[size_t(i)] == runs * i + triangle);
  // Long enough idle for the team thread to stop spinning and sleep, then run again.
  for (int round = 0; round < 3; ++round) {
    std::this_thread::sleep_for(std::chrono::milliseconds(30));
    std::atomic<int> calls{0};
    team.run(16, [&](int) { calls.fetch_add(1); });
    CHECK(calls.load() == 16);
  }
}

TEST_CASE("a ThreadTeam refuses a thread count below 1") {
  CHECK_THROWS_WITH_AS(ThreadTeam(0), "ThreadTeam: threads must be >= 1, got 0",
                       std::invalid_argument);
}
