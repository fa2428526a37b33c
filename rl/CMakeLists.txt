add_library(orthorl_rl statistics.cpp effective_rank.cpp report.cpp
  config.cpp
  dqn_config.cpp
  replay_buffer.cpp
  q_network.cpp
  run_writer.cpp
  signals.cpp
  build_info.cpp
  dqn.cpp
  sweep.cpp)
add_library(orthorl::rl ALIAS orthorl_rl)
target_link_libraries(orthorl_rl PUBLIC orthorl::nn orthorl::envs nlohmann_json::nlohmann_json)
# What built this binary, recorded in every config.json (rl/build_info.cpp).
set_source_files_properties(build_info.cpp PROPERTIES COMPILE_DEFINITIONS
  "ORTHORL_BUILD_GIT_COMMIT=\"${ORTHORL_GIT_COMMIT}\";ORTHORL_BUILD_COMPILER=\"${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}\";ORTHORL_BUILD_TYPE=\"${CMAKE_BUILD_TYPE}\";ORTHORL_BUILD_FLAGS=\"${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_RELEASE}\"")
