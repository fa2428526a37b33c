// Tensor: a dense, row-major array of rank <= 4 that owns contiguous storage.
//
// One template serves float (training) and double (gradient checks and theory). Matrix views
// are Eigen Maps over the storage, never copies: a tensor of shape (d0, ..., dn) is seen as a
// (d0 * ... * d(n-1), dn) row-major matrix. Element access is bounds-checked in Debug builds.
#pragma once

#include <Eigen/Core>
#include <Eigen/StdVector>
#include <array>
#include <cassert>
#include <cstdint>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <vector>

namespace orthorl {

// The shape of a tensor: up to four extents.
struct Shape {
  std::array<int, 4> dims{0, 0, 0, 0};
  int rank = 0;

  Shape() = default;
  Shape(std::initializer_list<int> d);

  int operator[](int i) const { return dims[i]; }
  int64_t numel() const;
  bool operator==(const Shape& o) const;
  bool operator!=(const Shape& o) const { return !(*this == o); }
  std::string str() const;  // "(3,4)"
};

template <typename T>
using MatrixRM = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

template <typename T>
class TensorT {
 public:
  using Scalar = T;
  using Matrix = MatrixRM<T>;
  using MatMap = Eigen::Map<Matrix>;
  using ConstMatMap = Eigen::Map<const Matrix>;
  using ArrMap = Eigen::Map<Eigen::Array<T, Eigen::Dynamic, 1>>;
  using ConstArrMap = Eigen::Map<const Eigen::Array<T, Eigen::Dynamic, 1>>;

  TensorT() = default;
  explicit TensorT(const Shape& s, T fill = T(0)) { resize(s); data_.assign(data_.size(), fill); }
  TensorT(std::initializer_list<int> s) : TensorT(Shape(s)) {}
  // A (rows, cols) tensor holding a copy of an Eigen matrix.
  static TensorT from_matrix(const Eigen::Ref<const Matrix>& m);
  // A tensor of the given shape holding a copy of values (numel must match).
  static TensorT from_values(const Shape& s, const std::vector<T>& values);

  // Change the shape; storage grows when needed and is never shrunk, so that buffers reused
  // every step stop allocating once they have reached their largest size.
  void resize(const Shape& s);
  // Reinterpret the same elements under another shape with the same numel.
  void reshape(const Shape& s);
  void fill(T v) { std::fill(data_.begin(), data_.begin() + numel_, v); }
  void zero() { fill(T(0)); }

  const Shape& shape() const { return shape_; }
  int rank() const { return shape_.rank; }
  int dim(int i) const { return shape_.dims[i]; }
  int64_t numel() const { return numel_; }
  // Rows and columns of the matrix view: all leading extents folded into rows.
  int rows() const { return shape_.rank == 0 ? 1 : int(numel_ / shape_.dims[shape_.rank - 1]); }
  int cols() const { return shape_.rank == 0 ? 1 : shape_.dims[shape_.rank - 1]; }

  T* data() { return data_.data(); }
  const T* data() const { return data_.data(); }
  T& operator[](int64_t i) {
    assert(i >= 0 && i < numel_);
    return data_[i];
  }
  T operator[](int64_t i) const {
    assert(i >= 0 && i < numel_);
    return data_[i];
  }
  T& at(int i, int j) {
    assert(shape_.rank == 2 && i >= 0 && i < shape_.dims[0] && j >= 0 && j < shape_.dims[1]);
    return data_[int64_t(i) * shape_.dims[1] + j];
  }
  T at(int i, int j) const {
    assert(shape_.rank == 2 && i >= 0 && i < shape_.dims[0] && j >= 0 && j < shape_.dims[1]);
    return data_[int64_t(i) * shape_.dims[1] + j];
  }

  MatMap mat() { return MatMap(data_.data(), rows(), cols()); }
  ConstMatMap mat() const { return ConstMatMap(data_.data(), rows(), cols()); }
  ArrMap array() { return ArrMap(data_.data(), numel_); }
  ConstArrMap array() const { return ConstArrMap(data_.data(), numel_); }

  // Element-wise conversion to another scalar type.
  template <typename U>
  TensorT<U> cast() const {
    TensorT<U> out(shape_);
    for (int64_t i = 0; i < numel_; ++i) out[i] = U(data_[i]);
    return out;
  }
  // Bitwise equality of shape and elements (the determinism contract's notion of "same").
  bool identical(const TensorT& o) const;

 private:
  Shape shape_;
  int64_t numel_ = 0;
  // 64-byte aligned storage: Eigen's vectorised reductions peel a head up to the first aligned
  // element, so an unaligned buffer would change the summation order, and with it the low bits,
  // from one allocation to the next (the determinism contract forbids that).
  std::vector<T, Eigen::aligned_allocator<T>> data_;
};

using Tensor = TensorT<float>;
using Tensor64 = TensorT<double>;

// Throws std::invalid_argument with "what: detail" when cond is false (API boundaries).
#define ORTHORL_CHECK(cond, msg)                                  \
  do {                                                            \
    if (!(cond)) throw std::invalid_argument(std::string() + msg); \
  } while (0)

}  // namespace orthorl
