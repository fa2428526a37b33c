add_library(orthorl_nn
  init.cpp
  activation.cpp
  linear.cpp
  conv2d.cpp
  layer_norm.cpp
  mlp.cpp
  ortho_projection.cpp
  optim.cpp
 )
add_library(orthorl::nn ALIAS orthorl_nn)
target_link_libraries(orthorl_nn PUBLIC orthorl::autograd)
