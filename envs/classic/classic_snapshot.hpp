// The snapshot of a classic control env: its random stream, its float64 state, step count and
// episode flags, as fixed-size bytes (Env::snapshot / Env::restore).
#pragma once

#include <array>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>

#include "tensor/rng.hpp"

namespace orthorl::envs {

struct ClassicSnapshot {
  Rng::State rng;
  std::array<double, 4> s;
  int32_t t;
  uint8_t started, ended;

  // Field by field, so that no padding byte reaches the file.
  std::string pack() const {
    std::string out;
    append(out, rng);
    append(out, s);
    append(out, t);
    append(out, started);
    append(out, ended);
    return out;
  }
  static ClassicSnapshot unpack(std::string_view bytes, const std::string& id) {
    constexpr size_t kSize = sizeof(Rng::State) + sizeof(std::array<double, 4>) + 4 + 2;
    if (bytes.size() != kSize)
      throw std::invalid_argument(id + ": snapshot of " + std::to_string(bytes.size()) +
                                  " bytes, expected " + std::to_string(kSize));
    ClassicSnapshot c;
    const char* p = bytes.data();
    read(p, c.rng);
    read(p, c.s);
    read(p, c.t);
    read(p, c.started);
    read(p, c.ended);
    return c;
  }

 private:
  template <typename U>
  static void append(std::string& out, const U& v) {
    out.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  template <typename U>
  static void read(const char*& p, U& v) {
    std::memcpy(&v, p, sizeof v);
    p += sizeof v;
  }
};

}  // namespace orthorl::envs
