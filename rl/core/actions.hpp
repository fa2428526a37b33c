// Discrete actions from a batch of per-action scores, as every agent's greedy or mode policy
// picks them.
#pragma once

#include <algorithm>
#include <vector>

#include "tensor/tensor.hpp"

namespace orthorl::rl {

// Row-wise argmax of (rows, A) scores (Q values, logits): the first maximum on ties.
inline void argmax_rows(const Tensor& x, std::vector<int>& out) {
  const int rows = x.rows(), a = x.cols();
  out.resize(size_t(rows));
  for (int i = 0; i < rows; ++i) {
    const float* r = x.data() + int64_t(i) * a;
    out[size_t(i)] = int(std::max_element(r, r + a) - r);
  }
}

}  // namespace orthorl::rl
