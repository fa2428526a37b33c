# One library in three layers: core/ (the run machinery every agent shares), agents/ (one
# algorithm per file), experiments/ (presets, sweeps, statistics, reports).
add_library(orthorl_rl
  core/build_info.cpp core/config.cpp core/effective_rank.cpp core/evaluator.cpp
  core/network.cpp core/overrides.cpp core/run.cpp core/run_lock.cpp core/run_writer.cpp
  core/progress.cpp core/signals.cpp
  agents/dqn.cpp agents/dqn_config.cpp agents/replay_buffer.cpp agents/returns.cpp
  agents/ppo.cpp agents/ppo_config.cpp agents/obs_normalizer.cpp agents/pqn.cpp
  agents/pqn_config.cpp
  experiments/manifold.cpp experiments/presets.cpp experiments/report.cpp
  experiments/report_format.cpp experiments/statistics.cpp experiments/sweep.cpp)
add_library(orthorl::rl ALIAS orthorl_rl)
target_link_libraries(orthorl_rl PUBLIC orthorl::nn orthorl::envs nlohmann_json::nlohmann_json)
# What built this binary, recorded in every config.json and printed by --version
# (rl/core/build_info.cpp); the commit comes from a header that every build refreshes.
add_dependencies(orthorl_rl orthorl_git_commit)
target_include_directories(orthorl_rl PRIVATE ${CMAKE_BINARY_DIR}/generated)
set_source_files_properties(core/build_info.cpp PROPERTIES COMPILE_DEFINITIONS
  "ORTHORL_VERSION=\"${PROJECT_VERSION}\";ORTHORL_BUILD_COMPILER=\"${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}\";ORTHORL_BUILD_TYPE=\"${CMAKE_BUILD_TYPE}\";ORTHORL_BUILD_FLAGS=\"${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_RELEASE}\"")
