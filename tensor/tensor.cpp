#include "tensor/tensor.hpp"

#include <cstring>

namespace orthorl {

Shape::Shape(std::initializer_list<int> d) {
  ORTHORL_CHECK(d.size() <= 4, "Shape: rank " + std::to_string(d.size()) + " exceeds 4");
  for (int v : d) {
    ORTHORL_CHECK(v >= 0, "Shape: negative extent " + std::to_string(v));
    dims[rank++] = v;
  }
}

int64_t Shape::numel() const {
  int64_t n = 1;
  for (int i = 0; i < rank; ++i) n *= dims[i];
  return n;
}

bool Shape::operator==(const Shape& o) const {
  if (rank != o.rank) return false;
  for (int i = 0; i < rank; ++i)
    if (dims[i] != o.dims[i]) return false;
  return true;
}

std::string Shape::str() const {
  std::string s = "(";
  for (int i = 0; i < rank; ++i) s += (i ? "," : "") + std::to_string(dims[i]);
  return s + ")";
}

template <typename T>
TensorT<T> TensorT<T>::from_matrix(const Eigen::Ref<const Matrix>& m) {
  TensorT t(Shape{int(m.rows()), int(m.cols())});
  t.mat() = m;
  return t;
}

template <typename T>
TensorT<T> TensorT<T>::from_values(const Shape& s, const std::vector<T>& values) {
  ORTHORL_CHECK(int64_t(values.size()) == s.numel(),
                "Tensor::from_values: " + std::to_string(values.size()) +
                    " values for shape " + s.str());
  TensorT t(s);
  std::copy(values.begin(), values.end(), t.data());
  return t;
}

template <typename T>
void TensorT<T>::resize(const Shape& s) {
  shape_ = s;
  numel_ = s.numel();
  if (int64_t(data_.size()) < numel_) data_.resize(numel_);
}

template <typename T>
void TensorT<T>::reshape(const Shape& s) {
  ORTHORL_CHECK(s.numel() == numel_,
                "Tensor::reshape: " + shape_.str() + " -> " + s.str() + ": element counts differ");
  shape_ = s;
}

template <typename T>
bool TensorT<T>::identical(const TensorT& o) const {
  return shape_ == o.shape_ && std::memcmp(data(), o.data(), numel_ * sizeof(T)) == 0;
}

template class TensorT<float>;
template class TensorT<double>;

}  // namespace orthorl
