# rt_controller: the hard real-time joint controller (DESIGN.md §4, §6). The header-only
# jerk-limited trajectory limiter lives in include/mtrf/rt_controller/limiter.hpp.
add_library(mtrf_rt_controller
  src/config_check.cpp
  src/controller.cpp
  src/controller_config.cpp
  src/joint_bus.cpp
  src/cycle_stats.cpp
  src/inbound.cpp
  src/rt_setup.cpp)
add_library(mtrf::rt_controller ALIAS mtrf_rt_controller)
target_include_directories(mtrf_rt_controller PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mtrf_rt_controller
  PUBLIC mtrf::safety mtrf::hw mtrf::lcmtypes mtrf::robot_bindings Threads::Threads
  PRIVATE mtrf::options)

add_executable(rt_controller src/main.cpp)
target_link_libraries(rt_controller PRIVATE mtrf::rt_controller CLI11::CLI11 mtrf::options)
set_target_properties(rt_controller PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
