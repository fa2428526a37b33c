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

TEST_CASE("a kernel larger than the image is refused naming the key and the accepted range") {
  Rng init(0), proj(1);
  NetworkConfig c = image_config(2);
  c.conv_kernel = 11;
  const envs::Space image = envs::make("Breakout-MinAtar")->observation_space();
  CHECK_THROWS_WITH_AS(BottleneckNet(image, c, {{"head", 3}}, init, proj),
                       doctest::Contains("accepted: 1 <= conv_kernel <= 10"), InputError);
}
