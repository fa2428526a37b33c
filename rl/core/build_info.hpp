// What built this binary and where it runs, recorded in every config.json.
#pragma once

#include <nlohmann/json.hpp>

namespace orthorl::rl {

// {"git_commit", "compiler", "build_type", "cxx_flags", "march_native", "eigen", "nlohmann_json",
//  "openmp", "omp_max_threads", "hostname", "cpu"}
nlohmann::json build_info();

}  // namespace orthorl::rl
