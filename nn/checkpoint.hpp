// Checkpoint: a versioned binary archive of named entries (float32 and float64 tensors, byte
// blobs), saved atomically, loaded with every length and a checksum verified.
//
// File format, version 1 (little-endian):
//   "ORTHORL\0"  u32 version  u32 entry_count
//   per entry, in name order: u32 name_len, name, u8 kind (0 f32, 1 f64, 2 bytes),
//     u8 rank, u32 dims[rank] (tensors only), u64 payload_bytes, payload
//   u64 FNV-1a hash of every byte before it
// Module weights are stored under "<prefix>/<parameter name>", optimizer state under
// "<prefix>/m/<name>", "<prefix>/v/<name>" and "<prefix>/t".
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <variant>
#include <vector>

#include "nn/optim.hpp"
#include "nn/param.hpp"

namespace orthorl::nn {

class Checkpoint {
 public:
  static constexpr uint32_t kVersion = 1;
  using Entry = std::variant<Tensor, Tensor64, std::string>;

  void put(const std::string& name, Entry e) { entries_[name] = std::move(e); }
  bool has(const std::string& name) const { return entries_.count(name) != 0; }
  // Copies a tensor entry into `out`, which must already have the entry's shape.
  template <typename T>
  void get(const std::string& name, TensorT<T>& out) const;
  const std::string& bytes(const std::string& name) const;
  const Entry& entry(const std::string& name) const { return find(name); }
  std::vector<std::string> names(const std::string& prefix = "") const;

  std::string serialize() const;
  static Checkpoint deserialize(const std::string& data, const std::string& origin);
  void save(const std::string& path) const;
  static Checkpoint load(const std::string& path);

  const std::string& origin() const { return origin_; }

 private:
  const Entry& find(const std::string& name) const;
  std::map<std::string, Entry> entries_;
  std::string origin_ = "checkpoint";
};

// Every parameter of a module under prefix.
template <typename T, typename Module>
void save_module(Checkpoint& c, const std::string& prefix, Module& m) {
  m.for_each_param("", [&](const std::string& name, ParamT<T>& p) {
    c.put(prefix + "/" + name, p.value);
  });
}

// Loads a module's parameters; the names and shapes under prefix must match the module
// exactly (a checkpoint of another architecture is refused, naming the first difference).
template <typename T, typename Module>
void load_module(const Checkpoint& c, const std::string& prefix, Module& m) {
  size_t count = 0;
  m.for_each_param("", [&](const std::string& name, ParamT<T>& p) {
    c.get(prefix + "/" + name, p.value);
    ++count;
  });
  const auto stored = c.names(prefix + "/");
  ORTHORL_CHECK(stored.size() == count,
                c.origin() + ": '" + prefix + "' holds " + std::to_string(stored.size()) +
                    " parameters but the model has " + std::to_string(count) +
                    " (a checkpoint of another architecture?)");
}

template <typename T>
void save_adam(Checkpoint& c, const std::string& prefix, const AdamT<T>& opt);
template <typename T>
void load_adam(const Checkpoint& c, const std::string& prefix, AdamT<T>& opt);

}  // namespace orthorl::nn
