// Archive: the one binary format of everything orthorl checkpoints (parameters, optimizer state,
// replay buffers, envs, vector envs, random streams, counters).
//
// An object describes itself once, in a member `void archive(Archive& ar)` that names each of
// its fields in order:
//   void archive(Archive& ar) { ar("steps", steps_); ar("rng", rng_); ar("weights", w_); }
// The same function writes (an Archive::writer()) and reads (an Archive::reader(bytes)), so
// saving and loading cannot drift apart. A field is a scalar (arithmetic, bool, enum), a string,
// a vector of scalars, a tensor, or an object with its own archive(); a name of a nested object
// is joined to its parent's with '/', and every error names the field by that path.
//
// Format, version 2 (little-endian, the machine's byte order):
//   "ORTHORL\0"  u32 version  u64 payload_bytes  payload  u64 FNV-1a of every byte before it
//   payload: the fields in visit order, each: u16 name_len, name, u8 kind, u8 element size, then
//     scalar: the element;  bytes: u64 n, n bytes;  vector: u64 n, n elements;
//     tensor: u8 rank, u32 dims[rank], the elements.
// Nothing is written as a memcpy of a struct, so no padding byte reaches a file and equal states
// give equal bytes. Reading verifies the magic, the version, the length and the checksum before
// any field, and then each field's name, kind and size: a truncated file, a flipped byte, another
// version or a reader that expects other fields all throw RunError naming the origin (a path)
// and the field, and leave the objects read so far to be discarded by the caller.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "tensor/error.hpp"
#include "tensor/tensor.hpp"

namespace orthorl {

class Archive {
 public:
  static constexpr uint32_t kVersion = 2;

  // An empty archive to write into.
  static Archive writer();
  // An archive over the bytes of a file (header and checksum verified here); origin names the
  // file in errors.
  static Archive reader(std::string bytes, std::string origin);
  static Archive load(const std::string& path);  // reader(read_file(path), path)

  bool reading() const { return reading_; }
  const std::string& origin() const { return origin_; }

  template <typename T>
  Archive& operator()(std::string_view name, T& value);
  // Writing only: a value that is not stored in a member (a size, a config to compare).
  template <typename T>
  Archive& operator()(std::string_view name, const T& value) {
    check_writing(name);
    return (*this)(name, const_cast<T&>(value));
  }

  // Writer: the complete file image. Reader: throws unless every field was read.
  std::string bytes() const;
  void save(const std::string& path) const;  // atomically (tensor/atomic_file.hpp)
  void expect_end() const;

  // Reader: every field's path and the bytes of its value, in order (for tests and tools that
  // compare two checkpoints field by field).
  std::vector<std::pair<std::string, std::string>> entries() const;

  // Throws RunError "origin: field 'path': what".
  [[noreturn]] void fail(std::string_view name, const std::string& what) const;

 private:
  enum class Kind : uint8_t { kScalar = 1, kBytes = 2, kVector = 3, kTensor = 4 };

  Archive() = default;
  void check_writing(std::string_view name) const;
  // The field header; on reading, checks it against what the caller expects.
  void header(std::string_view name, Kind kind, uint8_t element_size);
  void put(const void* p, size_t n) { payload_.append(static_cast<const char*>(p), n); }
  void take(void* p, size_t n, std::string_view name);
  template <typename T>
  void scalar(std::string_view name, T& v);
  std::string path(std::string_view name) const;

  bool reading_ = false;
  std::string origin_ = "archive";
  std::string payload_;
  size_t pos_ = 0;               // reading: next payload byte
  std::string prefix_;           // the path of the object being visited, "" or "a/b/"
};

// ---- implementation of the field kinds -------------------------------------------------

template <typename T>
void Archive::scalar(std::string_view name, T& v) {
  if constexpr (std::is_same_v<T, bool>) {
    uint8_t b = v ? 1 : 0;
    header(name, Kind::kScalar, 1);
    if (!reading_) return put(&b, 1);
    take(&b, 1, name);
    if (b > 1) fail(name, "a bool byte is " + std::to_string(b) + "; expected 0 or 1");
    v = b == 1;
  } else if constexpr (std::is_enum_v<T>) {
    auto u = static_cast<std::underlying_type_t<T>>(v);
    scalar(name, u);
    v = static_cast<T>(u);
  } else {
    header(name, Kind::kScalar, uint8_t(sizeof(T)));
    if (reading_) {
      take(&v, sizeof v, name);
    } else {
      put(&v, sizeof v);
    }
  }
}

template <typename T>
Archive& Archive::operator()(std::string_view name, T& value) {
  if constexpr (std::is_arithmetic_v<T> || std::is_enum_v<T>) {
    scalar(name, value);
  } else if constexpr (std::is_same_v<T, std::string>) {
    header(name, Kind::kBytes, 1);
    uint64_t n = value.size();
    if (reading_) {
      take(&n, sizeof n, name);
      if (n > payload_.size() - pos_) fail(name, "its length runs past the end of the payload");
      value.assign(payload_.data() + pos_, size_t(n));
      pos_ += size_t(n);
    } else {
      put(&n, sizeof n);
      put(value.data(), value.size());
    }
  } else if constexpr (std::is_bounded_array_v<T>) {
    // A fixed-size array: its extent is stored and must match on reading.
    using E = std::remove_extent_t<T>;
    static_assert(std::is_arithmetic_v<E> && !std::is_same_v<E, bool>,
                  "Archive: an array field holds numbers");
    header(name, Kind::kVector, uint8_t(sizeof(E)));
    uint64_t n = std::extent_v<T>;
    if (reading_) {
      take(&n, sizeof n, name);
      if (n != std::extent_v<T>)
        fail(name, std::to_string(n) + " elements stored; expected " +
                       std::to_string(std::extent_v<T>));
      take(value, sizeof value, name);
    } else {
      put(&n, sizeof n);
      put(value, sizeof value);
    }
  } else if constexpr (requires { typename T::value_type; value.data(); value.resize(0); }) {
    using E = typename T::value_type;
    static_assert(std::is_arithmetic_v<E> && !std::is_same_v<E, bool>,
                  "Archive: a vector field holds numbers (use uint8_t for flags)");
    header(name, Kind::kVector, uint8_t(sizeof(E)));
    uint64_t n = value.size();
    if (reading_) {
      take(&n, sizeof n, name);
      if (n > (payload_.size() - pos_) / sizeof(E))
        fail(name, "its length runs past the end of the payload");
      value.resize(size_t(n));
      take(value.data(), size_t(n) * sizeof(E), name);
    } else {
      put(&n, sizeof n);
      put(value.data(), value.size() * sizeof(E));
    }
  } else if constexpr (requires { value.shape(); value.numel(); value.resize(Shape{}); }) {
    using E = typename T::Scalar;
    header(name, Kind::kTensor, uint8_t(sizeof(E)));
    uint8_t rank = uint8_t(value.rank());
    if (reading_) {
      take(&rank, 1, name);
      if (rank > 4) fail(name, "rank " + std::to_string(rank) + "; expected at most 4");
      Shape s;
      s.rank = rank;
      for (int i = 0; i < rank; ++i) {
        uint32_t d = 0;
        take(&d, sizeof d, name);
        s.dims[i] = int(d);
      }
      // A tensor that already has a shape (a parameter) keeps it: the stored one must match.
      if (value.numel() > 0 && s != value.shape())
        fail(name, "stored shape " + s.str() + " differs from the model's " +
                       value.shape().str() + " (a checkpoint of another architecture?)");
      if (uint64_t(s.numel()) > (payload_.size() - pos_) / sizeof(E))
        fail(name, "its elements run past the end of the payload");
      value.resize(s);
      take(value.data(), size_t(s.numel()) * sizeof(E), name);
    } else {
      put(&rank, 1);
      for (int i = 0; i < rank; ++i) {
        const uint32_t d = uint32_t(value.dim(i));
        put(&d, sizeof d);
      }
      put(value.data(), size_t(value.numel()) * sizeof(E));
    }
  } else {
    static_assert(requires { value.archive(*this); },
                  "Archive: a field is a number, a string, a vector of numbers, a tensor, or an "
                  "object with a member archive(Archive&)");
    const size_t saved = prefix_.size();
    prefix_.append(name).push_back('/');
    value.archive(*this);
    prefix_.resize(saved);
  }
  return *this;
}

}  // namespace orthorl
