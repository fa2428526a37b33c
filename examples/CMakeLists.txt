# The teaching examples (docs/tutorial.md): standalone programs on the public headers, built by
# the default build and run by tests/examples, so that none of them rots.
foreach(example 01_tape 02_bottleneck 04_custom_op)
  add_executable(${example} ${example}.cpp)
  target_link_libraries(${example} PRIVATE orthorl::nn)
endforeach()
add_executable(03_trainability 03_trainability.cpp)
target_link_libraries(03_trainability PRIVATE orthorl::theory)
# An agent of its own, run by the orthorl command's own subcommands (cli/app.hpp).
add_executable(05_reinforce 05_reinforce.cpp)
target_link_libraries(05_reinforce PRIVATE orthorl::cli)
