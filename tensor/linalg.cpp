#include "tensor/linalg.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <Eigen/SVD>

namespace orthorl::linalg {

template <typename T>
Mat<T> thin_qr_q(const Mat<T>& a) {
  ORTHORL_CHECK(a.rows() >= a.cols(), "thin_qr_q: (" + std::to_string(a.rows()) + "," +
                                          std::to_string(a.cols()) + ") needs rows >= cols");
  using ColMat = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>;
  Eigen::HouseholderQR<ColMat> qr{ColMat(a)};
  ColMat q = qr.householderQ() * ColMat::Identity(a.rows(), a.cols());
  // Fix signs so that diag(R) >= 0.
  for (Eigen::Index j = 0; j < a.cols(); ++j)
    if (qr.matrixQR()(j, j) < 0) q.col(j) = -q.col(j);
  return Mat<T>(q);
}

template <typename T>
Svd<T> thin_svd(const Mat<T>& a) {
  using ColMat = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>;
  Eigen::JacobiSVD<ColMat> svd(ColMat(a), Eigen::ComputeThinU | Eigen::ComputeThinV);
  return {Mat<T>(svd.matrixU()), svd.singularValues(), Mat<T>(svd.matrixV())};
}

template <typename T>
Vec<T> singular_values(const Mat<T>& a) {
  using ColMat = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>;
  Eigen::JacobiSVD<ColMat> svd{ColMat(a)};
  return svd.singularValues();
}

template <typename T>
SymEig<T> sym_eig(const Mat<T>& a) {
  ORTHORL_CHECK(a.rows() == a.cols(), "sym_eig: matrix (" + std::to_string(a.rows()) + "," +
                                          std::to_string(a.cols()) + ") is not square");
  using ColMat = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>;
  Eigen::SelfAdjointEigenSolver<ColMat> es{ColMat(a)};
  return {es.eigenvalues(), Mat<T>(es.eigenvectors())};
}

template <typename T>
Vec<T> sym_eigenvalues(const Mat<T>& a) {
  ORTHORL_CHECK(a.rows() == a.cols(), "sym_eigenvalues: matrix (" + std::to_string(a.rows()) +
                                          "," + std::to_string(a.cols()) + ") is not square");
  using ColMat = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>;
  Eigen::SelfAdjointEigenSolver<ColMat> es(ColMat(a), Eigen::EigenvaluesOnly);
  return es.eigenvalues();
}

template <typename T>
T orthonormality_error(const Mat<T>& a) {
  Mat<T> g = a.transpose() * a;
  g -= Mat<T>::Identity(a.cols(), a.cols());
  return g.cwiseAbs().maxCoeff();
}

#define ORTHORL_INSTANTIATE(T)                     \
  template Mat<T> thin_qr_q<T>(const Mat<T>&);     \
  template Svd<T> thin_svd<T>(const Mat<T>&);      \
  template Vec<T> singular_values<T>(const Mat<T>&); \
  template Vec<T> sym_eigenvalues<T>(const Mat<T>&); \
  template SymEig<T> sym_eig<T>(const Mat<T>&);    \
  template T orthonormality_error<T>(const Mat<T>&);
ORTHORL_INSTANTIATE(float)
ORTHORL_INSTANTIATE(double)
#undef ORTHORL_INSTANTIATE

}  // namespace orthorl::linalg
