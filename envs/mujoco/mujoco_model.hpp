// MuJoCo's model and data behind RAII handles (MuJoCo 2.2.2, Debian's libmujoco-dev).
//
// An mjModel is immutable once compiled and shared (shared_ptr<const mjModel>) by every env
// that steps it; each env owns its mjData (unique_ptr with mj_deleteData). shared_model(path)
// hands every caller the same compiled model while any of them holds it, so the copies of a
// vector env made by the registry share one model.
//
// MuJoCo's global handlers are replaced the first time a model loads: a warning is silent,
// because every warning a step raises is read from mjData.warning and reported by the env (a
// truncated step flagged `unstable`), and an error (mju_error: MuJoCo's buffers full, a bad
// argument) throws RunError with MuJoCo's text instead of printing it and exiting the process.
#pragma once

#include <mujoco/mujoco.h>

#include <memory>
#include <string>
#include <string_view>

namespace orthorl::envs {

struct MjDataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using ModelPtr = std::shared_ptr<const mjModel>;
using DataPtr = std::unique_ptr<mjData, MjDataDeleter>;

// A model compiled from an MJCF file. A file that does not load throws InputError naming the
// path and carrying MuJoCo's own error text.
ModelPtr load_model(const std::string& path);
// load_model(path), or the model already loaded from path while someone still holds it.
ModelPtr shared_model(const std::string& path);
// Fresh data for m (mj_makeData), owned.
DataPtr make_data(const mjModel& m);
// The path of one of orthorl's model files (envs/mujoco/assets/, found from any working
// directory: the folder is fixed when the build is configured).
std::string asset_path(std::string_view file);

}  // namespace orthorl::envs
