// Row operations on batches that the agents share: the greedy action of each row, and a
// gather of rows into a minibatch.
#pragma once

#include <algorithm>
#include <span>
#include <vector>

#include "tensor/tensor.hpp"

namespace orthorl::rl {

// out[i] = argmax_j x(i, j) of x (rows, A), the first maximum on ties.
inline void argmax_rows(const Tensor& x, std::vector<int>& out) {
  const int rows = x.rows(), a = x.cols();
  out.resize(size_t(rows));
  for (int i = 0; i < rows; ++i) {
    const float* r = x.data() + int64_t(i) * a;
    out[size_t(i)] = int(std::max_element(r, r + a) - r);
  }
}

// Rows `rows` of src (R, O) into dst (rows.size(), O).
inline void copy_rows(std::span<const float> src, int o, std::span<const int> rows, Tensor& dst) {
  dst.resize(Shape{int(rows.size()), o});
  for (size_t r = 0; r < rows.size(); ++r)
    std::copy_n(src.data() + int64_t(rows[r]) * o, o, dst.data() + int64_t(r) * o);
}

}  // namespace orthorl::rl
