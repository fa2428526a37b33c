add_executable(orthorl
  main.cpp
  cmd_env.cpp
  cmd_train.cpp
  cmd_sweep.cpp)
target_include_directories(orthorl PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(orthorl PRIVATE orthorl::rl orthorl::envs CLI11::CLI11 nlohmann_json::nlohmann_json)
