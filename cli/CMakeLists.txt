# (temporary while cmd_env.cpp is being written)
if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_env.cpp)
  return()
endif()
add_executable(orthorl
  main.cpp
  cmd_env.cpp)
target_include_directories(orthorl PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(orthorl PRIVATE orthorl::envs CLI11::CLI11 nlohmann_json::nlohmann_json)
