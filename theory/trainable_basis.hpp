// Check 4 of issue 3: a trainable B (initialised orthonormal, trained end to end with W and
// theta). The proposition's trainability part no longer applies: A_t = B_t^T W_t leaves the
// direct C_t, and B_t leaves the orthonormal matrices; ||B_t^T B_t - I|| is reported over
// training. Twin: the tape's dL/dB against central differences.
#pragma once

#include "theory/check.hpp"
#include "theory/twin_training.hpp"

namespace orthorl::theory {

// Trainable B, the sizes and step size of the equivalence check.
TwinConfig trainable_defaults();

Check trainable_basis(const TwinConfig& cfg = trainable_defaults());

}  // namespace orthorl::theory
