// Check 3 of issue 3: a fixed Gaussian B (i.i.d. N(0, 1) entries, not orthonormal).
//   gaussian_preconditioner  the proof's one-step identity A_{t+1} = A_t - eta (B^T B) dL/dA
//                            holds at every step (with dL/dA from a direct probe at A_t);
//   gaussian_separation      so A_t and the direct C_t separate, and, at the same step size as
//                            an orthonormal B, ||A_t|| and the feature norms ||h|| grow (the
//                            paper's Humanoid figure in miniature); cond(B^T B) is reported,
//                            and a step-size sweep shows the Gaussian run blowing up first.
#pragma once

#include "theory/check.hpp"
#include "theory/twin_training.hpp"

namespace orthorl::theory {

// Gaussian B, small sizes, the step size of the orthonormal run it is compared with.
TwinConfig gaussian_defaults();

Check gaussian_preconditioner(const TwinConfig& cfg = gaussian_defaults());
Check gaussian_separation(const TwinConfig& cfg = gaussian_defaults());

}  // namespace orthorl::theory
