#include "nn/ortho_projection.hpp"

#include <cmath>

#include "autograd/ops.hpp"
#include "tensor/linalg.hpp"
#include "tensor/error.hpp"

namespace orthorl::nn {

ProjectionMode parse_projection_mode(const std::string& name) {
  if (name == "none") return ProjectionMode::kNone;
  if (name == "fixed") return ProjectionMode::kFixed;
  if (name == "trainable") return ProjectionMode::kTrainable;
  if (name == "gaussian") return ProjectionMode::kGaussian;
  throw InputError("unknown projection mode '" + name +
                              "'; accepted: none, fixed, trainable, gaussian");
}

ProjectionInit parse_projection_init(const std::string& name) {
  if (name == "qr") return ProjectionInit::kQr;
  if (name == "svd") return ProjectionInit::kSvd;
  if (name == "polar") return ProjectionInit::kPolar;
  throw InputError("unknown projection init '" + name + "'; accepted: qr, svd, polar");
}

std::string to_string(ProjectionMode m) {
  switch (m) {
    case ProjectionMode::kNone: return "none";
    case ProjectionMode::kFixed: return "fixed";
    case ProjectionMode::kTrainable: return "trainable";
    case ProjectionMode::kGaussian: return "gaussian";
  }
  return "?";
}

std::string to_string(ProjectionInit i) {
  switch (i) {
    case ProjectionInit::kQr: return "qr";
    case ProjectionInit::kSvd: return "svd";
    case ProjectionInit::kPolar: return "polar";
  }
  return "?";
}

namespace {

linalg::Mat<double> gaussian_matrix(int d, int k, Rng& rng) {
  linalg::Mat<double> g(d, k);
  for (int i = 0; i < d; ++i)
    for (int j = 0; j < k; ++j) g(i, j) = rng.normal();
  return g;
}

void check_dims(int d, int k, ProjectionMode mode) {
  ORTHORL_CHECK(d >= 1, "OrthoProjection: D = " + std::to_string(d) + "; accepted: D >= 1");
  ORTHORL_CHECK(k >= 1 && k <= d, "OrthoProjection: k = " + std::to_string(k) + " with D = " +
                                      std::to_string(d) + "; accepted: 1 <= k <= D");
  ORTHORL_CHECK(mode != ProjectionMode::kNone || k == d,
                "OrthoProjection: mode none is the identity, so k must equal D = " +
                    std::to_string(d) + ", got k = " + std::to_string(k));
}

}  // namespace

Tensor64 orthonormal_basis(int d, int k, ProjectionInit init, Rng& rng) {
  check_dims(d, k, ProjectionMode::kFixed);
  const linalg::Mat<double> g = gaussian_matrix(d, k, rng);
  linalg::Mat<double> b;
  switch (init) {
    case ProjectionInit::kQr:
      b = linalg::thin_qr_q<double>(g);
      break;
    case ProjectionInit::kSvd:
      b = linalg::thin_svd<double>(g).u;
      break;
    case ProjectionInit::kPolar: {
      // G (G^T G)^{-1/2} through the eigendecomposition of G^T G, eigenvalues floored.
      const auto e = linalg::sym_eig<double>(g.transpose() * g);
      const linalg::Vec<double> inv_sqrt = e.w.cwiseMax(1e-6).cwiseSqrt().cwiseInverse();
      b = g * e.v * inv_sqrt.asDiagonal() * e.v.transpose();
      break;
    }
  }
  return Tensor64::from_matrix(b);
}

template <typename T>
OrthoProjectionT<T>::OrthoProjectionT(int d_, int k_, ProjectionMode mode_, ProjectionInit init_,
                                      Rng& rng, bool layer_norm)
    : d(d_), k(k_), mode(mode_), init(init_) {
  check_dims(d, k, mode);
  if (mode == ProjectionMode::kGaussian) {
    basis = ParamT<T>("B", Shape{d, k}, false);
    basis.value = Tensor64::from_matrix(gaussian_matrix(d, k, rng)).template cast<T>();
  } else if (mode != ProjectionMode::kNone) {
    basis = ParamT<T>("B", Shape{d, k}, mode == ProjectionMode::kTrainable);
    basis.value = orthonormal_basis(d, k, init, rng).template cast<T>();
  }
  if (layer_norm) norm.emplace(out_features());
  check_invariant();
}

template <typename T>
OrthoProjectionT<T>::OrthoProjectionT(const TensorT<T>& b, ProjectionMode mode_, bool layer_norm)
    : mode(mode_) {
  ORTHORL_CHECK(b.rank() == 2, "OrthoProjection: basis shape " + b.shape().str() +
                                   "; accepted: (D, k)");
  d = b.dim(0);
  k = b.dim(1);
  check_dims(d, k, mode);
  if (mode != ProjectionMode::kNone) {
    basis = ParamT<T>("B", b.shape(), mode == ProjectionMode::kTrainable);
    basis.value = b;
  }
  if (layer_norm) norm.emplace(out_features());
  check_invariant();
}

template <typename T>
void OrthoProjectionT<T>::check_invariant() const {
  if (mode != ProjectionMode::kFixed && mode != ProjectionMode::kTrainable) return;
  const double tol = sizeof(T) == 4 ? 1e-6 : 1e-12;
  const double err = orthonormality_error();
  ORTHORL_CHECK(err <= tol, "OrthoProjection: basis (" + std::to_string(d) + "," +
                                std::to_string(k) + ") is not orthonormal: max |B^T B - I| = " +
                                std::to_string(err) + " exceeds " + std::to_string(tol) +
                                " (mode " + to_string(mode) +
                                " needs B^T B = I; use mode gaussian for a free basis)");
}

template <typename T>
double OrthoProjectionT<T>::orthonormality_error() const {
  if (mode == ProjectionMode::kNone) return 0.0;
  // Accumulate in float64 so that the check measures B, not the check's own rounding.
  const linalg::Mat<double> b = basis.value.mat().template cast<double>();
  return linalg::orthonormality_error<double>(b);
}

template <typename T>
Var OrthoProjectionT<T>::forward(Tape<T>& t, Var z) {
  const TensorT<T>& zv = t.value(z);
  ORTHORL_CHECK(zv.rank() == 2 && zv.dim(1) == d,
                "OrthoProjection: input " + zv.shape().str() + "; accepted: (N, " +
                    std::to_string(d) + ")");
  Var h = mode == ProjectionMode::kNone ? z : autograd::matmul(t, z, basis.use(t));
  return norm ? norm->forward(t, h) : h;
}

template struct OrthoProjectionT<float>;
template struct OrthoProjectionT<double>;

}  // namespace orthorl::nn
