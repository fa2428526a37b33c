# The command as a library (cli/app.hpp), so that a program with its own agent offers the same
# subcommands, and the orthorl binary that calls it.
add_library(orthorl_cli
  app.cpp
  cmd_env.cpp
  cmd_train.cpp
  cmd_sweep.cpp
  cmd_report.cpp
  cmd_demo.cpp
  cmd_eval.cpp
  cmd_manifold.cpp
  cmd_theory.cpp
  plots.cpp)
add_library(orthorl::cli ALIAS orthorl_cli)
target_link_libraries(orthorl_cli PUBLIC orthorl::rl orthorl::envs orthorl::theory
  PRIVATE CLI11::CLI11 nlohmann_json::nlohmann_json)
# tools/ (plot_report.py, plot_manifold.py) is found relative to the source tree.
target_compile_definitions(orthorl_cli PRIVATE ORTHORL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_executable(orthorl main.cpp)
target_link_libraries(orthorl PRIVATE orthorl::cli)
