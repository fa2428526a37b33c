add_library(orthorl_theory
  check.cpp
  low_rank_target.cpp
  twin_training.cpp
  sufficiency.cpp
  equivalence.cpp
  gaussian_basis.cpp
  trainable_basis.cpp
  johnson_lindenstrauss.cpp
  rank_threshold.cpp
  initializers.cpp
  registry.cpp)
add_library(orthorl::theory ALIAS orthorl_theory)
target_link_libraries(orthorl_theory PUBLIC orthorl::nn)
