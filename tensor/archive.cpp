#include "tensor/archive.hpp"

#include <algorithm>

#include "tensor/atomic_file.hpp"

namespace orthorl {

namespace {

constexpr char kMagic[8] = {'O', 'R', 'T', 'H', 'O', 'R', 'L', '\0'};
constexpr size_t kHeaderBytes = sizeof kMagic + sizeof(uint32_t) + sizeof(uint64_t);

uint64_t fnv1a(std::string_view bytes) {
  uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : bytes) h = (h ^ c) * 0x100000001b3ull;
  return h;
}

template <typename T>
T read_at(std::string_view bytes, size_t pos) {
  T v;
  std::memcpy(&v, bytes.data() + pos, sizeof v);
  return v;
}

}  // namespace

Archive Archive::writer() { return Archive(); }

Archive Archive::reader(std::string bytes, std::string origin) {
  Archive a;
  a.reading_ = true;
  a.origin_ = std::move(origin);
  const std::string_view b(bytes);
  auto bad = [&](const std::string& what) { throw RunError(a.origin_ + ": " + what); };
  if (b.size() < kHeaderBytes + sizeof(uint64_t) || std::memcmp(b.data(), kMagic, 8) != 0)
    bad("not an orthorl checkpoint (no ORTHORL header)");
  const auto version = read_at<uint32_t>(b, sizeof kMagic);
  if (version != kVersion)
    bad("checkpoint format version " + std::to_string(version) + "; this build reads version " +
        std::to_string(kVersion) + " only (rerun from scratch, or resume with the build that "
        "wrote it)");
  const auto n = read_at<uint64_t>(b, sizeof kMagic + sizeof(uint32_t));
  if (n != b.size() - kHeaderBytes - sizeof(uint64_t))
    bad("truncated or padded: the header announces " + std::to_string(n) + " payload bytes, the "
        "file holds " + std::to_string(b.size() - kHeaderBytes - sizeof(uint64_t)));
  const size_t body = b.size() - sizeof(uint64_t);
  if (read_at<uint64_t>(b, body) != fnv1a(b.substr(0, body)))
    bad("checksum mismatch: the file is corrupt");
  a.payload_ = std::string(b.substr(kHeaderBytes, size_t(n)));
  return a;
}

Archive Archive::load(const std::string& path) {
  std::string bytes;
  try {
    bytes = read_file(path);
  } catch (const std::exception& e) {
    throw RunError(e.what());
  }
  return reader(std::move(bytes), path);
}

std::string Archive::bytes() const {
  std::string out(kMagic, sizeof kMagic);
  const uint32_t version = kVersion;
  const uint64_t n = payload_.size();
  out.append(reinterpret_cast<const char*>(&version), sizeof version);
  out.append(reinterpret_cast<const char*>(&n), sizeof n);
  out += payload_;
  const uint64_t h = fnv1a(out);
  out.append(reinterpret_cast<const char*>(&h), sizeof h);
  return out;
}

void Archive::save(const std::string& path) const { atomic_write_file(path, bytes()); }

void Archive::expect_end() const {
  if (reading_ && pos_ != payload_.size())
    throw RunError(origin_ + ": " + std::to_string(payload_.size() - pos_) +
                   " bytes are left after the last field (written by another version?)");
}

std::vector<std::pair<std::string, std::string>> Archive::entries() const {
  std::vector<std::pair<std::string, std::string>> out;
  Archive walk = *this;
  walk.pos_ = 0;
  while (walk.pos_ < walk.payload_.size()) {
    uint16_t len = 0;
    walk.take(&len, sizeof len, "?");
    std::string name(len, '\0');
    walk.take(name.data(), len, "?");
    uint8_t kind = 0, size = 0;
    walk.take(&kind, 1, name);
    walk.take(&size, 1, name);
    const size_t start = walk.pos_;
    uint64_t count = 1;
    if (kind == uint8_t(Kind::kBytes) || kind == uint8_t(Kind::kVector)) {
      walk.take(&count, sizeof count, name);
    } else if (kind == uint8_t(Kind::kTensor)) {
      uint8_t rank = 0;
      walk.take(&rank, 1, name);
      for (int i = 0; i < rank; ++i) {
        uint32_t d = 0;
        walk.take(&d, sizeof d, name);
        count *= d;
      }
    } else if (kind != uint8_t(Kind::kScalar)) {
      walk.fail(name, "unknown kind " + std::to_string(kind));
    }
    if (count > (walk.payload_.size() - walk.pos_) / std::max<uint8_t>(size, 1))
      walk.fail(name, "the payload ends inside this field");
    walk.pos_ += size_t(count) * size;
    out.emplace_back(name, walk.payload_.substr(start, walk.pos_ - start));
  }
  return out;
}

std::string Archive::path(std::string_view name) const { return prefix_ + std::string(name); }

void Archive::fail(std::string_view name, const std::string& what) const {
  throw RunError(origin_ + ": field '" + path(name) + "': " + what);
}

void Archive::check_writing(std::string_view name) const {
  if (reading_) fail(name, "a computed value can be written but not read back into");
}

void Archive::take(void* p, size_t n, std::string_view name) {
  if (payload_.size() - pos_ < n) fail(name, "the payload ends inside this field");
  if (n == 0) return;  // an empty vector's data() may be null, which memcpy does not take
  std::memcpy(p, payload_.data() + pos_, n);
  pos_ += n;
}

void Archive::header(std::string_view name, Kind kind, uint8_t element_size) {
  const std::string full = path(name);
  if (!reading_) {
    const uint16_t len = uint16_t(full.size());
    put(&len, sizeof len);
    put(full.data(), full.size());
    put(&kind, 1);
    put(&element_size, 1);
    return;
  }
  uint16_t len = 0;
  take(&len, sizeof len, name);
  if (payload_.size() - pos_ < len) fail(name, "the payload ends inside a field name");
  const std::string_view stored(payload_.data() + pos_, len);
  pos_ += len;
  if (stored != full)
    fail(name, "found field '" + std::string(stored) + "' where this one was expected (a "
               "checkpoint of another agent, config or version?)");
  uint8_t k = 0, size = 0;
  take(&k, 1, name);
  take(&size, 1, name);
  if (k != uint8_t(kind) || size != element_size)
    fail(name, "stored as kind " + std::to_string(k) + " of " + std::to_string(size) +
                   "-byte elements; expected kind " + std::to_string(int(kind)) + " of " +
                   std::to_string(element_size));
}

}  // namespace orthorl
