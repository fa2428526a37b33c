# Google Benchmark programs, one per module they measure.
find_package(benchmark REQUIRED)

function(orthorl_benchmark name)
  add_executable(${name} ${name}.cpp)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE benchmark::benchmark ${ARGN})
endfunction()
orthorl_benchmark(bench_matmul orthorl::autograd)
orthorl_benchmark(bench_tape orthorl::autograd)
orthorl_benchmark(bench_projection orthorl::nn)
orthorl_benchmark(bench_dqn_step orthorl::rl)
orthorl_benchmark(bench_envs orthorl::envs)
orthorl_benchmark(bench_statistics orthorl::rl)
