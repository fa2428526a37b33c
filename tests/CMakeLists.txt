# One doctest executable per module, built from tests/<module>/*.cpp and registered with CTest.
find_package(doctest REQUIRED)

add_library(orthorl_test_main STATIC test_main.cpp)
target_link_libraries(orthorl_test_main PUBLIC doctest::doctest orthorl::options)
target_include_directories(orthorl_test_main PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_compile_definitions(orthorl_test_main PUBLIC
  ORTHORL_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")

function(orthorl_test_suite module)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(test_${module} ${sources})
  target_link_libraries(test_${module} PRIVATE orthorl_test_main ${ARGN})
  add_test(NAME ${module} COMMAND test_${module})
endfunction()

orthorl_test_suite(tensor orthorl::tensor)
orthorl_test_suite(envs orthorl::envs nlohmann_json::nlohmann_json)
# Pendulum's step is checked against the formulas evaluated in the test, rounded as the env does.
set_source_files_properties(envs/test_pendulum.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
# Humanoid-v4's reward terms (envs/test_humanoid.cpp, beside test_mujoco_tasks.cpp) are
# recomputed in NumPy's order and compared exactly: no FMA contraction either.
set_source_files_properties(envs/test_humanoid.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
# So is Reacher-v4's (envs/test_reacher.cpp), against an env compiled without FMA contraction.
set_source_files_properties(envs/test_reacher.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
# Pusher's reward terms are computed by hand in NumPy's operation order, as the env does (next to
# test_mujoco_tasks.cpp, which checks the other MuJoCo tasks).
set_source_files_properties(envs/test_pusher.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
orthorl_test_suite(autograd orthorl::autograd)
orthorl_test_suite(nn orthorl::nn)
orthorl_test_suite(rl orthorl::rl)
orthorl_test_suite(theory orthorl::theory)
orthorl_test_suite(cli orthorl::rl)
# The CLI tests run the orthorl binary itself.
if(TARGET test_cli)
  target_compile_definitions(test_cli PRIVATE ORTHORL_BINARY="$<TARGET_FILE:orthorl>")
  add_dependencies(test_cli orthorl)
endif()
# The emitted Slurm array, through the binary and run as an array task by bash.
orthorl_test_suite(cluster orthorl::tensor)
if(TARGET test_cluster)
  target_compile_definitions(test_cluster PRIVATE ORTHORL_BINARY="$<TARGET_FILE:orthorl>")
  add_dependencies(test_cluster orthorl)
endif()
# The examples' tests run the example programs themselves and read docs/tutorial.md.
orthorl_test_suite(examples orthorl::tensor nlohmann_json::nlohmann_json)
if(TARGET test_examples)
  target_compile_definitions(test_examples PRIVATE
    ORTHORL_EXAMPLES_DIR="$<TARGET_FILE_DIR:01_tape>"
    ORTHORL_TUTORIAL="${PROJECT_SOURCE_DIR}/docs/tutorial.md"
    ORTHORL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    ORTHORL_BINARY="$<TARGET_FILE:orthorl>")
  add_dependencies(test_examples orthorl 01_tape 02_bottleneck 03_trainability 04_custom_op
    05_reinforce)
endif()
# The emitted Slurm array against a real Slurm started by the test itself (tests/cluster/
# slurm_array.sh): skipped, with its reason, where slurm-wlm, munge or root are missing.
if(TARGET orthorl)
  add_test(NAME slurm_array
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cluster/slurm_array.sh $<TARGET_FILE:orthorl>)
  set_tests_properties(slurm_array PROPERTIES LABELS "slurm;cluster" SKIP_RETURN_CODE 77
                       TIMEOUT 300)
endif()
