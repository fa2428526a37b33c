// Test-only edits of an archive's bytes (the format in tensor/archive.hpp): one field's element
// set to another value and the checksum recomputed, so that a reader gets past its checks of the
// whole file and meets the field itself. The envs' tests use it to show that a restore checks
// every field's range; a plain flipped byte only shows the checksum at work.
#pragma once

#include <doctest/doctest.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

namespace orthorl::test {

// The offset of element `index` of the field at `path`, whose elements must be of `size` bytes.
inline size_t archive_element(const std::string& bytes, std::string_view path, size_t index,
                              size_t size) {
  // The payload runs from after the header (magic, version, length) to the checksum.
  constexpr size_t kHeader = 8 + 4 + 8;
  size_t pos = kHeader;
  const auto read = [&](auto& v) {
    std::memcpy(&v, bytes.data() + pos, sizeof v);
    pos += sizeof v;
  };
  while (pos < bytes.size() - 8) {
    uint16_t len = 0;
    read(len);
    const std::string_view name(bytes.data() + pos, len);
    pos += len;
    uint8_t kind = 0, element = 0;
    read(kind);
    read(element);
    uint64_t n = 1;
    if (kind == 2 || kind == 3) read(n);  // bytes, vector: a count
    if (kind == 4) {                      // tensor: rank and extents
      uint8_t rank = 0;
      read(rank);
      for (int i = 0; i < rank; ++i) {
        uint32_t d = 0;
        read(d);
        n *= d;
      }
    }
    if (name == path) {
      REQUIRE_MESSAGE(element == size,
                      "field " << path << " has " << int(element) << "-byte elements");
      REQUIRE_MESSAGE(index < n, "field " << path << " has " << n << " elements");
      return pos + index * size;
    }
    pos += size_t(n) * element;
  }
  FAIL("no field " << path << " in the archive");
  return 0;
}

// The FNV-1a checksum of every byte before the last eight, written into them.
inline void reseal(std::string& bytes) {
  uint64_t h = 0xcbf29ce484222325ull;
  for (size_t i = 0; i + 8 < bytes.size(); ++i)
    h = (h ^ static_cast<unsigned char>(bytes[i])) * 0x100000001b3ull;
  std::memcpy(bytes.data() + bytes.size() - 8, &h, sizeof h);
}

// bytes with element `index` of the field at `path` set to value, checksum recomputed.
template <typename T>
std::string with_field(std::string bytes, std::string_view path, T value, size_t index = 0) {
  std::memcpy(bytes.data() + archive_element(bytes, path, index, sizeof value), &value,
              sizeof value);
  reseal(bytes);
  return bytes;
}

// bytes with the bytes field at `path` holding value instead (its count and the payload length
// in the header adjusted), checksum recomputed: a checkpoint as another build would write it.
inline std::string with_bytes_field(std::string bytes, std::string_view path,
                                    std::string_view value) {
  constexpr size_t kLengthAt = 8 + 4;  // after the magic and the version
  const size_t start = archive_element(bytes, path, 0, 1);
  uint64_t count = 0, length = 0;
  std::memcpy(&count, bytes.data() + start - sizeof count, sizeof count);
  std::memcpy(&length, bytes.data() + kLengthAt, sizeof length);
  bytes.replace(start, size_t(count), value);
  length = length - count + value.size();
  count = value.size();
  std::memcpy(bytes.data() + start - sizeof count, &count, sizeof count);
  std::memcpy(bytes.data() + kLengthAt, &length, sizeof length);
  reseal(bytes);
  return bytes;
}

}  // namespace orthorl::test
