// Check 2 of issue 3, the proposition's trainability part with a fixed orthonormal B:
//   equivalence  gradient descent on (theta, W) moves A_t = B^T W_t (and theta_t) exactly as
//                gradient descent on the direct (theta, C) from C_0 = A_0;
//   chain_rule   the step of the proof that makes it so: dL/dW = B dL/dA, read off the tape,
//                with both gradients also held against central differences.
#pragma once

#include "theory/check.hpp"
#include "theory/twin_training.hpp"

namespace orthorl::theory {

// Small sizes, T = 1000 steps, fixed orthonormal B (QR init).
TwinConfig equivalence_defaults();

Check equivalence(const TwinConfig& cfg = equivalence_defaults());
Check chain_rule(const TwinConfig& cfg = equivalence_defaults());

}  // namespace orthorl::theory
