add_library(orthorl_envs
  env.cpp
  minatar/minatar_env.cpp)
add_library(orthorl::envs ALIAS orthorl_envs)
target_link_libraries(orthorl_envs PUBLIC orthorl::tensor)
