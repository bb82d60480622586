# host_learner: the learning host (docs/design.md §9). See README.md in this folder.

# mtrf::sac — the SAC engine: networks, losses, Adam, replay buffer, checkpoints, acting snapshot.
# Depends only on Eigen, yaml-cpp (config) and, when found, OpenMP (Eigen's two-thread GEMM).
add_library(mtrf_sac
  src/sac/adam.cpp
  src/sac/checkpoint.cpp
  src/sac/crc32.cpp
  src/sac/heap_tuning.cpp
  src/sac/linear.cpp
  src/sac/mlp.cpp
  src/sac/policy_mailbox.cpp
  src/sac/policy_snapshot.cpp
  src/sac/replay_buffer.cpp
  src/sac/rng.cpp
  src/sac/sac_agent.cpp
  src/sac/sac_config.cpp
  src/sac/sac_learner.cpp
  src/sac/squashed_gaussian.cpp
  src/sac/threads.cpp
)
add_library(mtrf::sac ALIAS mtrf_sac)
target_include_directories(mtrf_sac PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mtrf_sac PUBLIC Eigen3::Eigen PRIVATE yaml-cpp mtrf::options)
# GCC 12 reports false '(may be) used uninitialized' warnings inside its own AVX-512 intrinsics
# (_mm512_undefined_ps, GCC bug 105593) when Eigen is built with -march=native on AVX-512 CPUs:
# -Wmaybe-uninitialized in Release, -Wuninitialized with the sanitizers. PUBLIC because every
# consumer that instantiates Eigen kernels hits the same false positive.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(mtrf_sac PUBLIC -Wno-maybe-uninitialized)
  if(MTRF_SANITIZE OR MTRF_TSAN)
    target_compile_options(mtrf_sac PUBLIC -Wno-uninitialized)
  endif()
endif()

# Eigen parallelises its matrix products with OpenMP. It is PUBLIC on purpose: every translation
# unit that includes Eigen and links mtrf::sac must agree on EIGEN_HAS_OPENMP (one definition rule).
find_package(OpenMP COMPONENTS CXX)
if(OpenMP_CXX_FOUND)
  target_link_libraries(mtrf_sac PUBLIC OpenMP::OpenMP_CXX)
else()
  message(STATUS "mtrf_sac: OpenMP not found, the SAC engine runs single-threaded")
endif()

# ---- the host side of the robot (lead): LCM environment, tasks, the host_learner process -------
add_library(mtrf_host
  src/host/robot_env.cpp
  src/host/rnd.cpp)
add_library(mtrf::host ALIAS mtrf_host)
target_include_directories(mtrf_host PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mtrf_host PUBLIC mtrf::lcmtypes mtrf::sac PRIVATE mtrf::options)

# Training (issue 7): schedule of the four methods, policies, run folder, metrics, the trainer.
file(GLOB mtrf_host_train_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/host/train/*.cpp)
target_sources(mtrf_host PRIVATE ${mtrf_host_train_sources})
target_link_libraries(mtrf_host PRIVATE mtrf::robot_description mtrf::robot_bindings)

# Evaluation (issue 7): start-state archive, restores through the controller, the evaluator and
# the `eval` subcommand (src/host/eval/, globbed).
file(GLOB mtrf_host_eval_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/host/eval/*.cpp)
target_sources(mtrf_host PRIVATE ${mtrf_host_eval_sources})

# Task families (issue 7): the family classes under src/host/family/ (globbed, so each family adds
# only its own .cpp), the CSV state tables and the `graph` / `reward` subcommands.
file(GLOB mtrf_host_family_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/host/family/*.cpp)
target_sources(mtrf_host PRIVATE
  ${mtrf_host_family_sources}
  src/host/state_table.cpp
  src/host/tools/graph_tool.cpp
  src/host/tools/reward_tool.cpp
  src/host/tools/operator_tool.cpp)
target_link_libraries(mtrf_host PRIVATE yaml-cpp CLI11::CLI11)

# --stack in-process: the robots simulated in the host's process (sim_robot/). A library of its
# own, so mtrf::host itself never depends on the simulator.
add_library(mtrf_host_in_process src/host/in_process_robots.cpp)
add_library(mtrf::host_in_process ALIAS mtrf_host_in_process)
target_link_libraries(mtrf_host_in_process
  PUBLIC mtrf::host PRIVATE mtrf::sim_robot mtrf::robot_description mtrf::options)

add_executable(host_learner src/host/main.cpp)
target_link_libraries(host_learner PRIVATE mtrf::host mtrf::host_in_process mtrf::sac
                                           mtrf::robot_description mtrf::robot_bindings
                                           CLI11::CLI11 mtrf::options)
target_compile_definitions(host_learner PRIVATE MTRF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(host_learner PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
