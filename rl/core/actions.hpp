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

// The greedy actions of Q values (rows, A) and their values max_a Q, as a value-based agent's
// evaluation policy reports them (PolicyStep::actions and ::value).
inline void greedy_with_values(const Tensor& q, std::vector<int>& actions,
                               std::vector<float>& values) {
  argmax_rows(q, actions);
  values.resize(actions.size());
  for (size_t i = 0; i < values.size(); ++i) values[i] = q.data()[int64_t(i) * q.cols() + actions[i]];
}

}  // namespace orthorl::rl
