#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>

#include "envs/registry.hpp"
#include "rl/core/network.hpp"

using namespace orthorl;
using namespace orthorl::rl;

namespace {

NetworkConfig image_config(int k) {
  NetworkConfig c;
  c.encoder_layers = 1;
  c.encoder_width = 256;
  c.init = nn::Init::kOrthogonal;
  c.k = k;
  return c;
}

}  // namespace

TEST_CASE("an image observation space gets the conv encoder, a vector one the MLP alone") {
  Rng init(0), proj(1);
  const envs::Space image = envs::make("Breakout-MinAtar")->observation_space();  // (10,10,4)
  BottleneckNet net(image, image_config(3), {{"actor", 3, 0.01}, {"critic", 1, 1.0}}, init, proj,
                    std::sqrt(2.0));
  REQUIRE(net.conv.has_value());
  CHECK(net.conv->weight.value.shape() == Shape{16, 4, 3, 3});
  CHECK(net.encoder.in_features() == 16 * 8 * 8);
  CHECK(net.encoder.out_features() == 256);
  REQUIRE(net.heads.size() == 2);
  CHECK(net.heads[0].name == "actor");
  CHECK(net.heads[1].mlp.out_features() == 1);
  std::vector<std::string> names;
  net.for_each_param("", [&](const std::string& n, nn::Param&) { names.push_back(n); });
  CHECK(names.front() == "conv.weight");
  CHECK(names.back() == "critic.0.bias");

  const envs::Space vec = envs::make("CartPole-v1")->observation_space();
  BottleneckNet mlp(vec, NetworkConfig{}, {{"head", 2}}, init, proj);
  CHECK(!mlp.conv.has_value());
  CHECK(mlp.encoder.in_features() == 4);
}

TEST_CASE("the conv encoder reads MinAtar's HWC observations as (y, x, channel)") {
  Rng init(0), proj(1);
  const envs::Space image = envs::make("Breakout-MinAtar")->observation_space();
  BottleneckNet net(image, image_config(2), {{"head", 3}}, init, proj, std::sqrt(2.0));
  // One lit cell (y, x, c) = (4, 6, 2): conv output (f, i, j) = w(f, c, y - i, x - j) + b(f)
  // where the kernel covers the cell, b(f) elsewhere; z = relu(relu(conv) W + b).
  const int y = 4, x = 6, c = 2;
  Tensor obs(Shape{1, 400});
  obs[(y * 10 + x) * 4 + c] = 1;
  Tape<float> t;
  const auto f = net.features(t, t.leaf(obs));
  const Tensor& w = net.conv->weight.value;  // (16, 4, 3, 3)
  Tensor conv_out(Shape{1, 16 * 64});
  for (int o = 0; o < 16; ++o)
    for (int i = 0; i < 8; ++i)
      for (int j = 0; j < 8; ++j) {
        float v = net.conv->bias.value[o];
        if (y - i >= 0 && y - i < 3 && x - j >= 0 && x - j < 3)
          v += w[((o * 4 + c) * 3 + (y - i)) * 3 + (x - j)];
        conv_out[(o * 8 + i) * 8 + j] = std::max(v, 0.0f);
      }
  const nn::Linear& dense = net.encoder.layers[0];
  const Tensor& got = t.value(f.z);
  REQUIRE(got.shape() == Shape{1, 256});
  double worst = 0, biggest = 0;
  for (int o = 0; o < 256; ++o) {
    double z = dense.bias.value[o];
    for (int i = 0; i < 16 * 64; ++i) z += double(conv_out[i]) * dense.weight.value[i * 256 + o];
    z = std::max(z, 0.0);
    worst = std::max(worst, std::abs(got[o] - z));
    biggest = std::max(biggest, z);
  }
  CHECK(biggest > 0);
  CHECK(worst < 1e-5);
  CHECK(t.value(f.h).shape() == Shape{1, 2});
}

TEST_CASE("encoder_layer_norm puts a LayerNorm after the conv and the dense layer, as PQN's net") {
  Rng init(0), proj(1);
  const envs::Space image = envs::make("Breakout-MinAtar")->observation_space();
  NetworkConfig cfg = image_config(2);
  cfg.encoder_width = 32;
  cfg.encoder_layer_norm = true;
  BottleneckNet net(image, cfg, {{"q", 3}}, init, proj, std::sqrt(2.0));
  std::vector<std::string> names;
  net.for_each_param("", [&](const std::string& n, nn::Param&) { names.push_back(n); });
  CHECK(std::find(names.begin(), names.end(), "conv_norm.gamma") != names.end());
  CHECK(std::find(names.begin(), names.end(), "encoder.norm0.beta") != names.end());
  // Scale and shift away from 1 and 0, so that the test sees where they apply.
  Rng r(5);
  for (nn::LayerNorm* ln : {&*net.conv_norm, &net.encoder.norms[0]})
    for (int64_t i = 0; i < ln->gamma.value.numel(); ++i) {
      ln->gamma.value[i] = float(1 + 0.3 * r.normal());
      ln->beta.value[i] = float(0.2 * r.normal());
    }
  // Two lit cells; per position (i, j): u = LayerNorm over the 16 conv channels, relu, laid out
  // (i, j, f) (Flax's NHWC flatten); z = relu(LayerNorm(u W + b)).
  Tensor obs(Shape{1, 400});
  obs[(4 * 10 + 6) * 4 + 2] = 1;
  obs[(5 * 10 + 5) * 4 + 0] = 1;
  Tape<float> t;
  const auto f = net.features(t, t.leaf(obs));
  const Tensor& w = net.conv->weight.value;  // (16, 4, 3, 3)
  auto layer_norm = [](std::vector<double>& v, const nn::LayerNorm& ln) {
    double mean = 0, var = 0;
    for (double x : v) mean += x / double(v.size());
    for (double x : v) var += (x - mean) * (x - mean) / double(v.size());
    for (size_t q = 0; q < v.size(); ++q)
      v[q] = (v[q] - mean) / std::sqrt(var + 1e-6) * ln.gamma.value[int64_t(q)] +
             ln.beta.value[int64_t(q)];
  };
  std::vector<double> u(16 * 64);
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 8; ++j) {
      std::vector<double> v(16);
      for (int o = 0; o < 16; ++o) {
        v[size_t(o)] = net.conv->bias.value[o];
        for (int y = 0; y < 10; ++y)
          for (int x = 0; x < 10; ++x)
            for (int c = 0; c < 4; ++c)
              if (obs[(y * 10 + x) * 4 + c] != 0 && y - i >= 0 && y - i < 3 && x - j >= 0 &&
                  x - j < 3)
                v[size_t(o)] += w[((o * 4 + c) * 3 + (y - i)) * 3 + (x - j)];
      }
      layer_norm(v, *net.conv_norm);
      for (int o = 0; o < 16; ++o) u[size_t((i * 8 + j) * 16 + o)] = std::max(v[size_t(o)], 0.0);
    }
  const nn::Linear& dense = net.encoder.layers[0];
  std::vector<double> z(32);
  for (int o = 0; o < 32; ++o) {
    z[size_t(o)] = dense.bias.value[o];
    for (int i = 0; i < 16 * 64; ++i) z[size_t(o)] += u[size_t(i)] * dense.weight.value[i * 32 + o];
  }
  layer_norm(z, net.encoder.norms[0]);
  const Tensor& got = t.value(f.z);
  REQUIRE(got.shape() == Shape{1, 32});
  double worst = 0, zeros = 0;
  for (int o = 0; o < 32; ++o) {
    worst = std::max(worst, std::abs(got[o] - std::max(z[size_t(o)], 0.0)));
    zeros += z[size_t(o)] <= 0;
  }
  CHECK(zeros > 0);
  CHECK(zeros < 32);
  CHECK(worst < 1e-4);
}

TEST_CASE("a kernel larger than the image is refused naming the key and the accepted range") {
  Rng init(0), proj(1);
  NetworkConfig c = image_config(2);
  c.conv_kernel = 11;
  const envs::Space image = envs::make("Breakout-MinAtar")->observation_space();
  CHECK_THROWS_WITH_AS(BottleneckNet(image, c, {{"head", 3}}, init, proj),
                       doctest::Contains("accepted: 1 <= conv_kernel <= 10"), InputError);
}
