// OrthoProjection: the bottleneck h = B^T z of the paper, applied to a batch as H = Z B.
// Shapes: z (N, D), B (D, k), h (N, k).
//
// Invariant (modes fixed and trainable, at construction): B^T B = I_k, checked to 1e-6 in
// float32 and 1e-12 in float64. Modes:
//   none       identity, h = z (the unconstrained baseline; k must equal D)
//   fixed      orthonormal B, never trained: it takes no gradient and no optimizer state
//   trainable  initialised orthonormal, trained end to end (no re-orthonormalisation)
//   gaussian   fixed B with i.i.d. N(0, 1) entries, unscaled and not orthonormalised
// Inits of an orthonormal B from a Gaussian G (D, k):
//   qr     thin QR of G, column j times sign(R_jj) (Haar-uniform)
//   svd    the left singular vectors of G
//   polar  G (G^T G)^{-1/2}, eigenvalues of G^T G floored at 1e-6
// An optional LayerNorm after the projection serves PQN.
#pragma once

#include <optional>
#include <string>

#include "nn/layer_norm.hpp"
#include "nn/param.hpp"
#include "tensor/rng.hpp"

namespace orthorl::nn {

enum class ProjectionMode { kNone, kFixed, kTrainable, kGaussian };
enum class ProjectionInit { kQr, kSvd, kPolar };

ProjectionMode parse_projection_mode(const std::string& name);  // none|fixed|trainable|gaussian
ProjectionInit parse_projection_init(const std::string& name);  // qr|svd|polar
std::string to_string(ProjectionMode m);
std::string to_string(ProjectionInit i);

// An orthonormal (D, k) basis drawn by the given init, in float64.
Tensor64 orthonormal_basis(int d, int k, ProjectionInit init, Rng& rng);

template <typename T>
struct OrthoProjectionT {
  int d = 0, k = 0;
  ProjectionMode mode = ProjectionMode::kFixed;
  ProjectionInit init = ProjectionInit::kQr;
  ParamT<T> basis;                    // B (D, k); empty in mode none
  std::optional<LayerNormT<T>> norm;  // LayerNorm(k) after the projection

  OrthoProjectionT() = default;
  OrthoProjectionT(int d, int k, ProjectionMode mode, ProjectionInit init, Rng& rng,
                   bool layer_norm = false);
  // With a basis given explicitly: its shape must be (D, k) and, for fixed and trainable,
  // its columns orthonormal.
  OrthoProjectionT(const TensorT<T>& b, ProjectionMode mode, bool layer_norm = false);

  Var forward(Tape<T>& t, Var z);
  int out_features() const { return mode == ProjectionMode::kNone ? d : k; }
  // max |B^T B - I|, 0 in mode none.
  double orthonormality_error() const;

  template <typename F>
  void for_each_param(const std::string& prefix, F&& f) {
    if (mode != ProjectionMode::kNone) f(join_name(prefix, "B"), basis);
    if (norm) norm->for_each_param(join_name(prefix, "norm"), f);
  }

 private:
  void check_invariant() const;
};

using OrthoProjection = OrthoProjectionT<float>;

}  // namespace orthorl::nn
