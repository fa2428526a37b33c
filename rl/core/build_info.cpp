#include "rl/core/build_info.hpp"

#include <omp.h>
#include <unistd.h>

#include <Eigen/Core>
#include <fstream>
#include <string>

#include "git_commit.hpp"  // generated at every build (cmake/git_commit.cmake)
#include "tensor/gemm.hpp"

namespace orthorl::rl {

namespace {
std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown";
}
}  // namespace

nlohmann::json build_info() {
  char host[256] = {0};
  ::gethostname(host, sizeof host - 1);
  return {
      {"version", ORTHORL_VERSION},
      {"git_commit", ORTHORL_BUILD_GIT_COMMIT},
      {"compiler", ORTHORL_BUILD_COMPILER},
      {"build_type", ORTHORL_BUILD_TYPE},
      {"cxx_flags", ORTHORL_BUILD_FLAGS},
      {"march_native", bool(ORTHORL_NATIVE)},
      {"gemm", gemm_backend()},
      {"eigen", std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) +
                    "." + std::to_string(EIGEN_MINOR_VERSION)},
      {"nlohmann_json", std::to_string(NLOHMANN_JSON_VERSION_MAJOR) + "." +
                            std::to_string(NLOHMANN_JSON_VERSION_MINOR) + "." +
                            std::to_string(NLOHMANN_JSON_VERSION_PATCH)},
      {"openmp", int(_OPENMP)},
      {"omp_max_threads", omp_get_max_threads()},
      {"hostname", host},
      {"cpu", cpu_model()},
  };
}

std::string version_text() {
  const nlohmann::json b = build_info();
  auto line = [&](const char* label, const char* key) {
    const nlohmann::json& v = b.at(key);
    return std::string(label) + ": " + (v.is_string() ? v.get<std::string>() : v.dump()) + "\n";
  };
  return "orthorl " + b.at("version").get<std::string>() + "\n" + line("git commit", "git_commit") +
         line("GEMM", "gemm") + line("compiler", "compiler") + line("build type", "build_type") +
         line("-march=native", "march_native") + line("Eigen", "eigen");
}

}  // namespace orthorl::rl
