# rt_controller: the hard real-time joint controller (docs/design.md §4, §6). The header-only
# jerk-limited trajectory limiter lives in include/mtrf/rt_controller/limiter.hpp.
add_library(mtrf_rt_controller
  src/comms.cpp
  src/config_check.cpp
  src/controller.cpp
  src/controller_fault.cpp
  src/controller_recovery.cpp
  src/cycle_record.cpp
  src/controller_config.cpp
  src/joint_bus.cpp
  src/kinematic_model.cpp
  src/cycle_stats.cpp
  src/inbound.cpp
  src/rt_setup.cpp
  src/run_loop.cpp
  src/service_notify.cpp)
add_library(mtrf::rt_controller ALIAS mtrf_rt_controller)
target_include_directories(mtrf_rt_controller PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mtrf_rt_controller
  PUBLIC mtrf::safety mtrf::hw mtrf::lcmtypes mtrf::robot_bindings mujoco::mujoco Threads::Threads
  PRIVATE Eigen3::Eigen mtrf::options)

add_executable(rt_controller src/main.cpp)
target_link_libraries(rt_controller PRIVATE mtrf::rt_controller CLI11::CLI11 mtrf::options)
set_target_properties(rt_controller PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

# GCC 12 reports false -Wmaybe-uninitialized inside its own AVX-512 intrinsics when Eigen's
# dynamic-size products are compiled with -march=native (GCC PR 105593); only this file uses Eigen.
set_source_files_properties(src/kinematic_model.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
