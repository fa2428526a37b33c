// envs/mujoco/mujoco_model.hpp: loading, MuJoCo's error text, one model shared by every copy.
#include <doctest/doctest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "envs/mujoco/mujoco_env.hpp"
#include "envs/mujoco/mujoco_model.hpp"
#include "envs/registry.hpp"
#include "envs/vector_env.hpp"
#include "tensor/error.hpp"

using orthorl::InputError;
namespace envs = orthorl::envs;

namespace {
// The message of the InputError that f throws ("" when it throws none).
template <typename F>
std::string input_error(F f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("a model file that does not exist is refused with its path and MuJoCo's text") {
  const std::string path = "/nonexistent/orthorl/cheetah.xml";
  const std::string what = input_error([&] { envs::load_model(path); });
  CAPTURE(what);
  CHECK(what.find("MuJoCo model file '" + path + "' does not load: ") == 0);
  // MuJoCo's own words follow (2.2.2: "resource not found via provider or OS filesystem: ...").
  CHECK(what.size() > ("MuJoCo model file '" + path + "' does not load: ").size() + 10);
}

TEST_CASE("a malformed model file is refused with MuJoCo's parser error and the line") {
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / "orthorl_test_bad_model.xml";
  std::ofstream(path) << "<mujoco>\n  <worldbody>\n    <body name='a'>\n  </worldbody>\n</mujoco>\n";
  const std::string what = input_error([&] { envs::load_model(path.string()); });
  std::filesystem::remove(path);
  CAPTURE(what);
  CHECK(what.find("MuJoCo model file '" + path.string() + "' does not load: ") == 0);
  CHECK(what.find("XML parse error") != std::string::npos);
  CHECK(what.find("Line number=3") != std::string::npos);
}

TEST_CASE("a model with an unknown attribute is refused with MuJoCo's schema error") {
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / "orthorl_test_schema_model.xml";
  std::ofstream(path) << "<mujoco><worldbody><geom type='sphere' size='1' colour='red'/>"
                         "</worldbody></mujoco>\n";
  const std::string what = input_error([&] { envs::load_model(path.string()); });
  std::filesystem::remove(path);
  CAPTURE(what);
  CHECK(what.find("does not load: ") != std::string::npos);
  CHECK(what.find("colour") != std::string::npos);
}

TEST_CASE("orthorl's model files load from any working directory") {
  const std::filesystem::path cwd = std::filesystem::current_path();
  std::filesystem::current_path(std::filesystem::temp_directory_path());
  for (const char* file : {"half_cheetah.xml", "hopper.xml", "walker2d.xml"}) {
    CAPTURE(file);
    CHECK(envs::load_model(envs::asset_path(file)) != nullptr);
  }
  CHECK(envs::make("Hopper-v4")->id() == "Hopper-v4");
  std::filesystem::current_path(cwd);
}

TEST_CASE("every copy a factory makes steps one shared model and owns its data") {
  const auto factory = [] { return envs::make("HalfCheetah-v4"); };
  envs::VectorEnv v(3, factory, 1);
  const auto& a = dynamic_cast<envs::MujocoEnv&>(v.env(0));
  const auto& b = dynamic_cast<envs::MujocoEnv&>(v.env(2));
  CHECK(&a.model() == &b.model());
  CHECK(&a.data() != &b.data());
}

TEST_CASE("a MuJoCo error inside the physics throws RunError with MuJoCo's text, not exit") {
  // HalfCheetah's model with a stack too small for one forward pass: MuJoCo's mju_error, which
  // by default prints and exits the process.
  const envs::ModelPtr m = envs::load_model(envs::asset_path("half_cheetah.xml"));
  const envs::ModelPtr small(mj_copyModel(nullptr, m.get()),
                             [](const mjModel* p) { mj_deleteModel(const_cast<mjModel*>(p)); });
  const_cast<mjModel*>(small.get())->nstack = 50;
  const envs::DataPtr d = envs::make_data(*small);
  CHECK_THROWS_WITH_AS(mj_forward(small.get(), d.get()), doctest::Contains("MuJoCo: "),
                       orthorl::RunError);
}
