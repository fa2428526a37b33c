// Small linear algebra over Eigen, for the projection and the diagnostics.
// All functions take and return row-major dynamic matrices of float or double.
#pragma once

#include <Eigen/Core>

#include "tensor/tensor.hpp"

namespace orthorl::linalg {

template <typename T>
using Mat = MatrixRM<T>;
template <typename T>
using Vec = Eigen::Matrix<T, Eigen::Dynamic, 1>;

// Thin QR of A (m x n, m >= n): Q (m x n) with orthonormal columns, each column j multiplied
// by sign(R_jj) so that R has a non-negative diagonal (a Haar-uniform Q for Gaussian A).
template <typename T>
Mat<T> thin_qr_q(const Mat<T>& a);

// Thin SVD: A = U diag(s) V^T with U (m x p), s descending (p), V (n x p), p = min(m, n).
template <typename T>
struct Svd {
  Mat<T> u;
  Vec<T> s;
  Mat<T> v;
};
template <typename T>
Svd<T> thin_svd(const Mat<T>& a);

// Singular values of A in descending order. (Both SVDs are Eigen's JacobiSVD: Eigen 3.4's
// BDCSVD indexes out of range in its deflation step on some inputs.)
template <typename T>
Vec<T> singular_values(const Mat<T>& a);

// Symmetric eigendecomposition: A = V diag(w) V^T, w ascending.
template <typename T>
struct SymEig {
  Vec<T> w;
  Mat<T> v;
};
template <typename T>
SymEig<T> sym_eig(const Mat<T>& a);

// Eigenvalues alone of a symmetric A, ascending.
template <typename T>
Vec<T> sym_eigenvalues(const Mat<T>& a);

// Largest absolute entry of A^T A - I: how far the columns of A are from orthonormal.
template <typename T>
T orthonormality_error(const Mat<T>& a);

}  // namespace orthorl::linalg
