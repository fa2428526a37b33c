// Check 1 of issue 3, the proposition's representational-sufficiency part:
//   sufficiency   for every k >= r the paper's construction (L = U_r S^1/2, R = S^1/2 V_r^T,
//                 zero-padded U*, A*, W* = B A*) realises Theta* phi exactly through
//                 H(B^T W* phi), with a linear head and with a ReLU MLP head;
//   eckart_young  for k < r no k-dimensional bottleneck gets there: the least error that least
//                 squares reaches equals the Eckart-Young tail sum_{i > k} sigma_i^2 > 0.
// Legend: N states, D feature width, m outputs, r = rank(Theta*), k bottleneck width.
#pragma once

#include <cstdint>

#include "nn/ortho_projection.hpp"
#include "theory/check.hpp"

namespace orthorl::theory {

struct SufficiencyConfig {
  int n = 64;     // states N
  int d = 10;     // feature width D
  int m = 5;      // outputs m
  int r = 3;      // rank of Theta*
  int k_min = 3;  // sufficiency: widths k_min..k_max (the claim needs k_min >= r)
  int k_max = 10;
  nn::ProjectionMode mode = nn::ProjectionMode::kFixed;  // gaussian breaks W* = B A*
  bool whiten = true;        // eckart_young: Phi^T Phi / N = I, so the sample tail is Theta*'s
  int als_iterations = 500;  // eckart_young: alternating least-squares sweeps
  uint64_t seed = 1;
};

Check sufficiency(const SufficiencyConfig& cfg = {});
Check eckart_young(const SufficiencyConfig& cfg = {});

}  // namespace orthorl::theory
