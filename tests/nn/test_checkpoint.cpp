#include <doctest/doctest.h>

#include "module_grad.hpp"
#include "nn/checkpoint.hpp"
#include "nn/mlp.hpp"
#include "nn/optim.hpp"

using namespace orthorl;
using namespace orthorl::nn;

namespace {
// A module and its optimizer as one checkpointed object.
struct Trained {
  MLP& net;
  Adam& opt;
  void archive(Archive& ar) {
    archive_params<float>(ar, net);
    ar("adam", opt);
  }
};
}  // namespace

TEST_CASE("a module and its Adam state round-trip bit-exactly through an archive") {
  for (bool radam : {false, true}) {
    CAPTURE(radam);
    Rng rng(31);
    MLP net({4, 8, 2}, Activation::kReLU, Init::kLecunNormal, rng);
    auto params = parameters<float>(net);
    for (auto* p : params)
      for (int64_t i = 0; i < p->grad.numel(); ++i) p->grad[i] = float(rng.normal());
    AdamConfig c{1e-3};
    c.radam = radam;
    Adam opt(params, c);
    for (int s = 0; s < 7; ++s) opt.step();  // RAdam: past its momentum steps
    Archive out = Archive::writer();
    Trained a{net, opt};
    out("net", a);

    Rng other(99);
    MLP net2({4, 8, 2}, Activation::kReLU, Init::kLecunNormal, other);
    Adam opt2(parameters<float>(net2), c);
    Archive in = Archive::reader(out.bytes(), "test");
    Trained b{net2, opt2};
    in("net", b);
    in.expect_end();
    auto p2 = parameters<float>(net2);
    for (size_t i = 0; i < params.size(); ++i) CHECK(p2[i]->value.identical(params[i]->value));
    for (size_t i = 0; i < opt.m.size(); ++i) {
      CHECK(opt2.m[i].identical(opt.m[i]));
      CHECK(opt2.v[i].identical(opt.v[i]));
    }
    CHECK(opt2.t == 7);
    // Both continue with the same next step.
    auto p2b = parameters<float>(net2);
    for (size_t i = 0; i < params.size(); ++i) p2b[i]->grad.array() = params[i]->grad.array();
    opt.step();
    opt2.step();
    for (size_t i = 0; i < params.size(); ++i) CHECK(p2[i]->value.identical(params[i]->value));
  }
}

TEST_CASE("reading refuses another architecture, naming the parameter and the shapes") {
  Rng rng(32);
  MLP net({4, 8, 2}, Activation::kReLU, Init::kLecunNormal, rng);
  Archive out = Archive::writer();
  archive_params<float>(out, net);
  const std::string bytes = out.bytes();
  MLP wider({4, 16, 2}, Activation::kReLU, Init::kLecunNormal, rng);
  Archive a = Archive::reader(bytes, "f");
  CHECK_THROWS_WITH_AS(archive_params<float>(a, wider),
                       doctest::Contains("'0.weight': stored shape (4,8) differs from the "
                                         "model's (4,16)"),
                       RunError);
  MLP deeper({4, 8, 8, 2}, Activation::kReLU, Init::kLecunNormal, rng);
  Archive b = Archive::reader(bytes, "f");
  CHECK_THROWS_WITH_AS(archive_params<float>(b, deeper), doctest::Contains("'1.weight'"), RunError);
  MLP shallow({4, 2}, Activation::kReLU, Init::kLecunNormal, rng);
  Archive c = Archive::reader(bytes, "f");
  CHECK_THROWS_AS(archive_params<float>(c, shallow), RunError);
}
