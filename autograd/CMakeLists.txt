add_library(orthorl_autograd
  tape.cpp
  ops_elementwise.cpp
  ops_reduce.cpp
  ops_linalg.cpp
  ops_shape.cpp
  ops_norm.cpp
  ops_conv.cpp
  ops_composite.cpp
  ops_distribution.cpp
  gradcheck.cpp)
add_library(orthorl::autograd ALIAS orthorl_autograd)
target_link_libraries(orthorl_autograd PUBLIC orthorl::tensor)
