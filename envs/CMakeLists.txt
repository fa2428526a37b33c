add_library(orthorl_envs
  env.cpp
  env_options.cpp
  vector_env.cpp
  registry.cpp
  checker.cpp
  random_policy.cpp
  trace.cpp
  classic/classic_checkpoint.cpp
  classic/cartpole.cpp
  classic/acrobot.cpp
  classic/pendulum.cpp
  minatar/minatar_options.cpp
  minatar/minatar_env.cpp
  minatar/breakout.cpp
  minatar/freeway.cpp
  minatar/asterix.cpp
  minatar/space_invaders.cpp
  minatar/seaquest.cpp
  mujoco/mujoco_model.cpp
  mujoco/mujoco_options.cpp
  mujoco/mujoco_env.cpp
  mujoco/half_cheetah.cpp
  mujoco/planar_walker.cpp
  mujoco/hopper.cpp
  mujoco/walker2d.cpp
  mujoco/humanoid.cpp
  mujoco/reacher.cpp

  mujoco/pusher.cpp)
add_library(orthorl::envs ALIAS orthorl_envs)
target_link_libraries(orthorl_envs PUBLIC orthorl::tensor mujoco::mujoco)
# MuJoCo's model files are read from the source tree, from any working directory.
set_source_files_properties(mujoco/mujoco_model.cpp PROPERTIES
  COMPILE_DEFINITIONS ORTHORL_MUJOCO_ASSETS="${CMAKE_CURRENT_SOURCE_DIR}/mujoco/assets")
# Classic control and Humanoid's reward sums must match NumPy's arithmetic: no FMA contraction.
set_source_files_properties(classic/acrobot.cpp classic/pendulum.cpp mujoco/humanoid.cpp PROPERTIES
  COMPILE_OPTIONS -ffp-contract=off)
# Reacher's reset noise, distance and ctrl cost are rounded alike in every build (no FMA
# contraction), so that its golden trace holds in the release and the sanitizer builds.
set_source_files_properties(mujoco/reacher.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
# Pusher's reward is a weighted sum of distances in NumPy's operation order: no FMA contraction.
set_source_files_properties(mujoco/pusher.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
# CartPole's four Euler updates stay scalar: packed into one 4-wide add they make the next step's
# theta, and so its sin and cos, wait for this step's x_dot at the end of the longest chain, and
# consecutive steps can no longer overlap in the pipeline (BM_Env_step/CartPole-v1 shows it).
set_source_files_properties(classic/cartpole.cpp PROPERTIES
  COMPILE_OPTIONS "-ffp-contract=off;-fno-tree-slp-vectorize")
