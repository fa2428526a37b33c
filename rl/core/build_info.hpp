// What built this binary and where it runs, recorded in every config.json.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace orthorl::rl {

// {"version", "git_commit", "compiler", "build_type", "cxx_flags", "march_native", "eigen", "nlohmann_json",
//  "openmp", "omp_max_threads", "hostname", "cpu"}
nlohmann::json build_info();

// What `orthorl --version` prints: the version, then one "name: value" line each for the git
// commit ("unknown" outside git, "-dirty" with uncommitted changes), the GEMM backend, the
// compiler, the build type, -march=native and Eigen.
std::string version_text();

}  // namespace orthorl::rl
