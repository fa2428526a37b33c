add_executable(orthorl
  main.cpp
  cmd_env.cpp
  cmd_train.cpp
  cmd_sweep.cpp
  cmd_report.cpp
  cmd_demo.cpp
  cmd_eval.cpp
  cmd_theory.cpp)
target_include_directories(orthorl PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(orthorl PRIVATE orthorl::rl orthorl::envs orthorl::theory CLI11::CLI11 nlohmann_json::nlohmann_json)
# tools/ (plot_report.py) is found relative to the source tree.
target_compile_definitions(orthorl PRIVATE ORTHORL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
