cmake_minimum_required(VERSION 3.22)
project(orthorl VERSION 0.1.0 LANGUAGES CXX)

# Options people change: native code generation (recorded in every run's metadata).
option(ORTHORL_NATIVE "Compile with -march=native" ON)
option(ORTHORL_BUILD_TESTS "Build the doctest suites" ON)
option(ORTHORL_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(ORTHORL_GEMM_KERNEL "float32 products on orthorl's AVX-512 kernels (tensor/gemm.hpp); OFF: Eigen's" ON)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
# Debian's libmujoco-dev 2.2.2 (its target needs libqhull-dev's include folder).
find_package(mujoco 2.2 REQUIRED)

# One INTERFACE target carries warnings and the code-generation flags for every module.
add_library(orthorl_options INTERFACE)
add_library(orthorl::options ALIAS orthorl_options)
target_compile_options(orthorl_options INTERFACE -Wall -Wextra -Wpedantic
  # GCC 12 false positives: inside its own AVX-512 intrinsics as Eigen inlines them, and on
  # std::string concatenation at -O3 (GCC bugs 105562 and 105329).
  -Wno-maybe-uninitialized -Wno-restrict)
# Eigen's GEMM takes its blocking workspace from the heap above this size (default 128 KB), which
# costs a malloc, a free and page faults per product at widths >= 160: keep it on the stack.
target_compile_definitions(orthorl_options INTERFACE EIGEN_DONT_PARALLELIZE
  EIGEN_STACK_ALLOCATION_LIMIT=1048576
  ORTHORL_NATIVE=$<BOOL:${ORTHORL_NATIVE}>
  ORTHORL_GEMM_KERNEL=$<BOOL:${ORTHORL_GEMM_KERNEL}>)
if(ORTHORL_NATIVE)
  target_compile_options(orthorl_options INTERFACE -march=native)
endif()
target_link_libraries(orthorl_options INTERFACE Eigen3::Eigen OpenMP::OpenMP_CXX)

# The commit every output records, looked up at every build, not only when CMake configures
# (cmake/git_commit.cmake); the other build facts are in rl/CMakeLists.txt.
set(ORTHORL_GIT_COMMIT_HEADER ${CMAKE_BINARY_DIR}/generated/git_commit.hpp)
add_custom_target(orthorl_git_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUT=${ORTHORL_GIT_COMMIT_HEADER}
          -P ${CMAKE_SOURCE_DIR}/cmake/git_commit.cmake
  BYPRODUCTS ${ORTHORL_GIT_COMMIT_HEADER} VERBATIM)

add_subdirectory(tensor)
add_subdirectory(autograd)
add_subdirectory(nn)
add_subdirectory(theory)
add_subdirectory(envs)
add_subdirectory(rl)
add_subdirectory(cli)
add_subdirectory(examples)
if(ORTHORL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ORTHORL_BUILD_BENCH)
  add_subdirectory(bench)
endif()
