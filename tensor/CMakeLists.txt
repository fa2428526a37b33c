add_library(orthorl_tensor tensor.cpp rng.cpp linalg.cpp gemm.cpp atomic_file.cpp archive.cpp)
add_library(orthorl::tensor ALIAS orthorl_tensor)
target_include_directories(orthorl_tensor PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(orthorl_tensor PUBLIC orthorl::options)
