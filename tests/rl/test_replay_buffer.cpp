#include <doctest/doctest.h>

#include "rl/agents/replay_buffer.hpp"

using namespace orthorl;
using namespace orthorl::rl;

namespace {
std::string bytes_of(ReplayBuffer& b) {
  Archive ar = Archive::writer();
  ar("buffer", b);
  return ar.bytes();
}
}  // namespace

TEST_CASE("the replay buffer keeps the last capacity transitions and round-trips") {
  ReplayBuffer b(3, 2);
  for (int i = 0; i < 5; ++i) {
    const float o[2] = {float(i), 0}, n[2] = {float(i + 1), 0};
    b.add(o, i % 2, float(i), n, i == 4);
  }
  CHECK(b.size() == 3);
  Rng rng(1);
  ReplayBuffer::Batch batch;
  b.sample(200, rng, batch);
  for (int i = 0; i < 200; ++i) {
    CHECK(batch.obs[2 * i] >= 2.0f);  // 0 and 1 were overwritten
    CHECK(batch.next_obs[2 * i] == batch.obs[2 * i] + 1);
    CHECK(batch.reward[i] == batch.obs[2 * i]);
    CHECK(batch.not_terminated[i] == (batch.obs[2 * i] == 4.0f ? 0.0f : 1.0f));
  }
  const std::string bytes = bytes_of(b);
  ReplayBuffer c(3, 2);
  Archive in = Archive::reader(bytes, "test");
  in("buffer", c);
  in.expect_end();
  CHECK(bytes_of(c) == bytes);
  ReplayBuffer wrong(4, 2);
  Archive again = Archive::reader(bytes, "test");
  CHECK_THROWS_WITH_AS(again("buffer", wrong), doctest::Contains("capacity 3"), RunError);
}
