// A gather of rows into a minibatch, as the agents that collect rollouts share it (the greedy
// action of each row is rl/core/actions.hpp's).
#pragma once

#include <algorithm>
#include <span>
#include <vector>

#include "tensor/tensor.hpp"

namespace orthorl::rl {

// Rows `rows` of src (R, O) into dst (rows.size(), O).
inline void copy_rows(std::span<const float> src, int o, std::span<const int> rows, Tensor& dst) {
  dst.resize(Shape{int(rows.size()), o});
  for (size_t r = 0; r < rows.size(); ++r)
    std::copy_n(src.data() + int64_t(rows[r]) * o, o, dst.data() + int64_t(r) * o);
}

}  // namespace orthorl::rl
