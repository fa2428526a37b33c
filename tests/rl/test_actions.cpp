// The discrete action helpers every agent's policy uses (rl/core/actions.hpp).
#include <doctest/doctest.h>

#include "rl/core/actions.hpp"

using namespace orthorl;

TEST_CASE("argmax_rows takes the first maximum; greedy_with_values reports max_a Q beside it") {
  const Tensor q = Tensor::from_values(Shape{3, 3}, {1, 3, 2, 5, 4, 5, -1, -2, -3});
  std::vector<int> actions;
  rl::argmax_rows(q, actions);
  CHECK(actions == std::vector<int>{1, 0, 0});
  std::vector<float> values = {7, 7, 7, 7};  // resized to one value per row
  rl::greedy_with_values(q, actions, values);
  CHECK(actions == std::vector<int>{1, 0, 0});
  CHECK(values == std::vector<float>{3, 5, -1});
}
