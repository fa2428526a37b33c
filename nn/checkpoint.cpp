#include "nn/checkpoint.hpp"

#include <cstring>

#include "tensor/atomic_file.hpp"

namespace orthorl::nn {

namespace {

constexpr char kMagic[8] = {'O', 'R', 'T', 'H', 'O', 'R', 'L', '\0'};

uint64_t fnv1a(const char* p, size_t n) {
  uint64_t h = 0xcbf29ce484222325ull;
  for (size_t i = 0; i < n; ++i) h = (h ^ uint8_t(p[i])) * 0x100000001b3ull;
  return h;
}

template <typename U>
void put_raw(std::string& out, U v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof v);
}

// Bounds-checked reader over the file's bytes.
struct Reader {
  const std::string& data;
  const std::string& origin;
  size_t pos = 0;
  void need(size_t n) const {
    ORTHORL_CHECK(pos + n <= data.size(),
                  origin + ": file is truncated (needs " + std::to_string(pos + n) +
                      " bytes, has " + std::to_string(data.size()) + ")");
  }
  template <typename U>
  U raw() {
    need(sizeof(U));
    U v;
    std::memcpy(&v, data.data() + pos, sizeof v);
    pos += sizeof v;
    return v;
  }
  std::string take(size_t n) {
    need(n);
    std::string s = data.substr(pos, n);
    pos += n;
    return s;
  }
};

template <typename T>
void put_tensor(std::string& out, uint8_t kind, const TensorT<T>& t) {
  put_raw<uint8_t>(out, kind);
  put_raw<uint8_t>(out, uint8_t(t.rank()));
  for (int i = 0; i < t.rank(); ++i) put_raw<uint32_t>(out, uint32_t(t.dim(i)));
  put_raw<uint64_t>(out, uint64_t(t.numel() * sizeof(T)));
  out.append(reinterpret_cast<const char*>(t.data()), t.numel() * sizeof(T));
}

template <typename T>
TensorT<T> take_tensor(Reader& r) {
  const int rank = r.raw<uint8_t>();
  ORTHORL_CHECK(rank <= 4, r.origin + ": corrupt entry (rank " + std::to_string(rank) + ")");
  Shape s;
  s.rank = rank;
  for (int i = 0; i < rank; ++i) s.dims[i] = int(r.raw<uint32_t>());
  const uint64_t bytes = r.raw<uint64_t>();
  ORTHORL_CHECK(bytes == uint64_t(s.numel()) * sizeof(T),
                r.origin + ": corrupt entry (payload size does not match shape " + s.str() + ")");
  r.need(bytes);
  TensorT<T> t(s);
  std::memcpy(t.data(), r.data.data() + r.pos, bytes);
  r.pos += bytes;
  return t;
}

}  // namespace

const Checkpoint::Entry& Checkpoint::find(const std::string& name) const {
  auto it = entries_.find(name);
  ORTHORL_CHECK(it != entries_.end(), origin_ + ": no entry '" + name +
                                          "' (a checkpoint of another architecture or run?)");
  return it->second;
}

template <typename T>
void Checkpoint::get(const std::string& name, TensorT<T>& out) const {
  const Entry& e = find(name);
  const TensorT<T>* t = std::get_if<TensorT<T>>(&e);
  ORTHORL_CHECK(t != nullptr, origin_ + ": entry '" + name + "' is not a " +
                                  (sizeof(T) == 4 ? "float32" : "float64") + " tensor");
  ORTHORL_CHECK(t->shape() == out.shape(), origin_ + ": entry '" + name + "' has shape " +
                                               t->shape().str() + " but the model expects " +
                                               out.shape().str());
  out = *t;
}

const std::string& Checkpoint::bytes(const std::string& name) const {
  const std::string* s = std::get_if<std::string>(&find(name));
  ORTHORL_CHECK(s != nullptr, origin_ + ": entry '" + name + "' is not a byte blob");
  return *s;
}

std::vector<std::string> Checkpoint::names(const std::string& prefix) const {
  std::vector<std::string> out;
  for (const auto& [name, e] : entries_)
    if (name.compare(0, prefix.size(), prefix) == 0) out.push_back(name);
  return out;
}

std::string Checkpoint::serialize() const {
  std::string out(kMagic, sizeof kMagic);
  put_raw<uint32_t>(out, kVersion);
  put_raw<uint32_t>(out, uint32_t(entries_.size()));
  for (const auto& [name, e] : entries_) {
    put_raw<uint32_t>(out, uint32_t(name.size()));
    out += name;
    if (const Tensor* t = std::get_if<Tensor>(&e)) {
      put_tensor(out, 0, *t);
    } else if (const Tensor64* t = std::get_if<Tensor64>(&e)) {
      put_tensor(out, 1, *t);
    } else {
      const std::string& b = std::get<std::string>(e);
      put_raw<uint8_t>(out, 2);
      put_raw<uint64_t>(out, b.size());
      out += b;
    }
  }
  put_raw<uint64_t>(out, fnv1a(out.data(), out.size()));
  return out;
}

Checkpoint Checkpoint::deserialize(const std::string& data, const std::string& origin) {
  Checkpoint c;
  c.origin_ = origin;
  ORTHORL_CHECK(data.size() >= sizeof kMagic + 16 && std::memcmp(data.data(), kMagic, 8) == 0,
                origin + ": not an orthorl checkpoint (bad magic or too short)");
  uint64_t stored;
  std::memcpy(&stored, data.data() + data.size() - 8, 8);
  ORTHORL_CHECK(stored == fnv1a(data.data(), data.size() - 8),
                origin + ": checksum mismatch (the file is corrupt or truncated)");
  const std::string body = data.substr(0, data.size() - 8);
  Reader r{body, origin};
  r.pos = sizeof kMagic;
  const uint32_t version = r.raw<uint32_t>();
  ORTHORL_CHECK(version == kVersion, origin + ": format version " + std::to_string(version) +
                                         "; this build reads version " +
                                         std::to_string(kVersion));
  const uint32_t count = r.raw<uint32_t>();
  for (uint32_t i = 0; i < count; ++i) {
    const std::string name = r.take(r.raw<uint32_t>());
    const uint8_t kind = r.raw<uint8_t>();
    if (kind == 0) {
      c.entries_[name] = take_tensor<float>(r);
    } else if (kind == 1) {
      c.entries_[name] = take_tensor<double>(r);
    } else if (kind == 2) {
      c.entries_[name] = r.take(r.raw<uint64_t>());
    } else {
      throw std::invalid_argument(origin + ": corrupt entry '" + name + "' (kind " +
                                  std::to_string(kind) + ")");
    }
  }
  ORTHORL_CHECK(r.pos == body.size(), origin + ": trailing bytes after the last entry");
  return c;
}

void Checkpoint::save(const std::string& path) const { atomic_write_file(path, serialize()); }

Checkpoint Checkpoint::load(const std::string& path) {
  return deserialize(read_file(path), "checkpoint '" + path + "'");
}

template <typename T>
void save_adam(Checkpoint& c, const std::string& prefix, const AdamT<T>& opt) {
  Tensor64 step(Shape{1});
  step[0] = double(opt.t);
  c.put(prefix + "/t", step);
  for (size_t i = 0; i < opt.params.size(); ++i) {
    c.put(prefix + "/m/" + opt.params[i]->name + "#" + std::to_string(i), opt.m[i]);
    c.put(prefix + "/v/" + opt.params[i]->name + "#" + std::to_string(i), opt.v[i]);
  }
}

template <typename T>
void load_adam(const Checkpoint& c, const std::string& prefix, AdamT<T>& opt) {
  Tensor64 step(Shape{1});
  c.get(prefix + "/t", step);
  opt.t = int64_t(step[0]);
  for (size_t i = 0; i < opt.params.size(); ++i) {
    c.get(prefix + "/m/" + opt.params[i]->name + "#" + std::to_string(i), opt.m[i]);
    c.get(prefix + "/v/" + opt.params[i]->name + "#" + std::to_string(i), opt.v[i]);
  }
  ORTHORL_CHECK(c.names(prefix + "/m/").size() == opt.params.size(),
                c.origin() + ": optimizer '" + prefix + "' state for " +
                    std::to_string(c.names(prefix + "/m/").size()) + " parameters, model has " +
                    std::to_string(opt.params.size()));
}

template void Checkpoint::get<float>(const std::string&, TensorT<float>&) const;
template void Checkpoint::get<double>(const std::string&, TensorT<double>&) const;
template void save_adam<float>(Checkpoint&, const std::string&, const AdamT<float>&);
template void save_adam<double>(Checkpoint&, const std::string&, const AdamT<double>&);
template void load_adam<float>(const Checkpoint&, const std::string&, AdamT<float>&);
template void load_adam<double>(const Checkpoint&, const std::string&, AdamT<double>&);

}  // namespace orthorl::nn
