// The bytes of a MinAtar snapshot (MinAtarEnv::snapshot / restore), shared by the five games.
//
// A state is written scalar by scalar in a fixed order, never as a memcpy of a struct, so that
// no padding byte reaches a file and equal states give equal bytes. Each game's state struct has
// one static member template visit(state, f) that calls f on every field in order (a fixed-size
// array or list: its size and every slot); SnapshotWriter and SnapshotReader are the two f's, so
// writing and reading cannot drift apart.
//
// Encoding: int as 4 bytes, bool as one byte 0 or 1, uint64_t and double as 8 bytes, in the
// machine's byte order (as the classic control and VectorEnv snapshots).
#pragma once

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>

namespace orthorl::envs {

static_assert(sizeof(int) == 4, "MinAtar snapshots store int fields as 4 bytes");

// Appends each visited scalar's bytes to out.
struct SnapshotWriter {
  std::string& out;

  template <typename T>
  void operator()(const T& v) const {
    static_assert(std::is_arithmetic_v<T>, "a snapshot field is a scalar");
    if constexpr (std::is_same_v<T, bool>) {
      out.push_back(v ? 1 : 0);
    } else {
      out.append(reinterpret_cast<const char*>(&v), sizeof v);
    }
  }
};

// Reads the visited scalars back in the same order. Running past the end, or a bool byte other
// than 0 or 1, throws std::invalid_argument naming the env.
class SnapshotReader {
 public:
  SnapshotReader(std::string_view bytes, std::string id) : bytes_(bytes), id_(std::move(id)) {}

  template <typename T>
  void operator()(T& v) {
    static_assert(std::is_arithmetic_v<T>, "a snapshot field is a scalar");
    if constexpr (std::is_same_v<T, bool>) {
      uint8_t b = 0;
      (*this)(b);
      if (b > 1)
        throw std::invalid_argument(id_ + ": snapshot byte " + std::to_string(pos_ - 1) + " is " +
                                    std::to_string(b) + " where a bool (0 or 1) is expected");
      v = b == 1;
    } else {
      if (bytes_.size() - pos_ < sizeof v)
        throw std::invalid_argument(id_ + ": snapshot is truncated: " +
                                    std::to_string(bytes_.size()) + " bytes end inside a field");
      std::memcpy(&v, bytes_.data() + pos_, sizeof v);
      pos_ += sizeof v;
    }
  }

  // Consume n raw bytes (a tag or a name).
  std::string_view take(size_t n) {
    if (bytes_.size() - pos_ < n)
      throw std::invalid_argument(id_ + ": snapshot is truncated: " +
                                  std::to_string(bytes_.size()) + " bytes end inside the header");
    const std::string_view s = bytes_.substr(pos_, n);
    pos_ += n;
    return s;
  }

  size_t remaining() const { return bytes_.size() - pos_; }

 private:
  std::string_view bytes_;
  std::string id_;
  size_t pos_ = 0;
};

// A whole state read with its visitor; the caller checks its ranges (set_game_state).
template <typename State>
State read_state(SnapshotReader& in) {
  State s;
  State::visit(s, in);
  return s;
}

// A whole state appended with its visitor.
template <typename State>
void write_state(std::string& out, const State& s) {
  State::visit(s, SnapshotWriter{out});
}

}  // namespace orthorl::envs
