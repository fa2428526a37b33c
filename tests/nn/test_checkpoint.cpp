#include <cstdio>
#include <filesystem>

#include "module_grad.hpp"
#include "nn/checkpoint.hpp"
#include "nn/mlp.hpp"
#include "tensor/atomic_file.hpp"

using namespace orthorl;
using namespace orthorl::nn;

namespace {
std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("orthorl_test_" + name)).string();
}
}  // namespace

TEST_CASE("a module and its Adam state round-trip bit-exactly through a file") {
  Rng rng(31);
  MLP net({4, 8, 2}, Activation::kReLU, Init::kLecunNormal, rng);
  auto params = parameters<float>(net);
  for (auto* p : params)
    for (int64_t i = 0; i < p->grad.numel(); ++i) p->grad[i] = float(rng.normal());
  Adam opt(params, AdamConfig{1e-3});
  opt.step();
  opt.step();
  Checkpoint c;
  save_module<float>(c, "net", net);
  save_adam(c, "adam", opt);
  c.put("rng", std::string("\x01\x02\x00\x03", 4));
  const std::string path = temp_path("roundtrip.ckpt");
  c.save(path);

  Rng other(99);
  MLP net2({4, 8, 2}, Activation::kReLU, Init::kLecunNormal, other);
  Adam opt2(parameters<float>(net2), AdamConfig{1e-3});
  const Checkpoint back = Checkpoint::load(path);
  load_module<float>(back, "net", net2);
  load_adam(back, "adam", opt2);
  auto p2 = parameters<float>(net2);
  for (size_t i = 0; i < params.size(); ++i) CHECK(p2[i]->value.identical(params[i]->value));
  for (size_t i = 0; i < opt.m.size(); ++i) {
    CHECK(opt2.m[i].identical(opt.m[i]));
    CHECK(opt2.v[i].identical(opt.v[i]));
  }
  CHECK(opt2.t == 2);
  CHECK(back.bytes("rng") == std::string("\x01\x02\x00\x03", 4));
  CHECK(back.serialize() == c.serialize());
  std::filesystem::remove(path);
}

TEST_CASE("loading refuses another architecture, naming the entry and the shapes") {
  Rng rng(32);
  MLP net({4, 8, 2}, Activation::kReLU, Init::kLecunNormal, rng);
  Checkpoint c;
  save_module<float>(c, "net", net);
  MLP wider({4, 16, 2}, Activation::kReLU, Init::kLecunNormal, rng);
  CHECK_THROWS_WITH_AS(load_module<float>(c, "net", wider),
                       doctest::Contains("'net/0.weight' has shape (4,8) but the model expects (4,16)"),
                       std::invalid_argument);
  MLP deeper({4, 8, 8, 2}, Activation::kReLU, Init::kLecunNormal, rng);
  CHECK_THROWS_WITH_AS(load_module<float>(c, "net", deeper), doctest::Contains("net/1.weight"),
                       std::invalid_argument);
  MLP shallow({4, 2}, Activation::kReLU, Init::kLecunNormal, rng);
  CHECK_THROWS_AS(load_module<float>(c, "net", shallow), std::invalid_argument);
  CHECK_THROWS_WITH_AS(load_module<float>(c, "other", net), doctest::Contains("no entry 'other/"),
                       std::invalid_argument);
}

TEST_CASE("truncated, corrupt and foreign files are refused with a clear message") {
  Rng rng(33);
  MLP net({3, 5, 1}, Activation::kTanh, Init::kXavierUniform, rng);
  Checkpoint c;
  save_module<float>(c, "net", net);
  const std::string good = c.serialize();
  CHECK_THROWS_WITH_AS(Checkpoint::deserialize(good.substr(0, good.size() / 2), "f"),
                       doctest::Contains("checksum"), std::invalid_argument);
  std::string flipped = good;
  flipped[40] ^= 0x10;
  CHECK_THROWS_WITH_AS(Checkpoint::deserialize(flipped, "f"), doctest::Contains("corrupt"),
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(Checkpoint::deserialize("hello world, not a checkpoint", "f"),
                       doctest::Contains("not an orthorl checkpoint"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(Checkpoint::load("/nonexistent/dir/x.ckpt"),
                       doctest::Contains("/nonexistent/dir/x.ckpt"), std::invalid_argument);
}

TEST_CASE("an atomic write replaces the file whole and leaves no temporary behind") {
  const std::string path = temp_path("atomic.txt");
  atomic_write_file(path, "first");
  atomic_write_file(path, "second, longer");
  CHECK(read_file(path) == "second, longer");
  for (const auto& e : std::filesystem::directory_iterator(std::filesystem::temp_directory_path()))
    CHECK(e.path().string().find("orthorl_test_atomic.txt.tmp") == std::string::npos);
  std::filesystem::remove(path);
}
