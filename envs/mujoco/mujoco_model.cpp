#include "envs/mujoco/mujoco_model.hpp"

#include <map>
#include <mutex>

#include "tensor/error.hpp"

namespace orthorl::envs {

namespace {

// MuJoCo's handlers (see mujoco_model.hpp): warnings are counted in mjData, errors throw.
void silent_warning(const char*) {}
[[noreturn]] void throwing_error(const char* msg) { throw RunError(std::string("MuJoCo: ") + msg); }

void install_handlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_warning = silent_warning;
    mju_user_error = throwing_error;
  });
}

}  // namespace

ModelPtr load_model(const std::string& path) {
  install_handlers();
  char error[1024] = "";
  mjModel* m = mj_loadXML(path.c_str(), nullptr, error, sizeof error);
  if (!m)
    throw InputError("MuJoCo model file '" + path + "' does not load: " +
                     (error[0] ? std::string(error) : std::string("no error text")));
  return ModelPtr(m, [](const mjModel* p) { mj_deleteModel(const_cast<mjModel*>(p)); });
}

ModelPtr shared_model(const std::string& path) {
  // Models by path, held weakly: a model lives as long as the envs that step it.
  static std::mutex mutex;
  static std::map<std::string, std::weak_ptr<const mjModel>> loaded;
  const std::lock_guard<std::mutex> lock(mutex);
  if (ModelPtr m = loaded[path].lock()) return m;
  ModelPtr m = load_model(path);
  loaded[path] = m;
  return m;
}

DataPtr make_data(const mjModel& m) {
  install_handlers();
  mjData* d = mj_makeData(&m);
  if (!d) throw RunError("MuJoCo: mj_makeData could not allocate the simulation data");
  return DataPtr(d);
}

std::string asset_path(std::string_view file) {
  return std::string(ORTHORL_MUJOCO_ASSETS) + "/" + std::string(file);
}

}  // namespace orthorl::envs
