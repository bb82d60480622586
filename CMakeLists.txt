cmake_minimum_required(VERSION 3.25)
project(mtrf VERSION 0.1.0 LANGUAGES C CXX)

# Reset-free multi-task RL stack for a dexterous hand-arm robot. Layout: docs/design.md §2.
# Dependencies flow one way:
#   robot_description, lcmtypes, hw, safety  ->  rt_controller, sim_bridge  ->  sim_robot  ;
#   lcmtypes -> host_learner (library)  ;  host_learner (program) -> sim_robot

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(MTRF_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MTRF_TSAN "Build with ThreadSanitizer" OFF)
option(MTRF_NATIVE_ARCH "Optimise for the build machine's CPU (-march=native)" ON)
option(MTRF_WERROR "Treat warnings as errors" ON)
option(MTRF_BUILD_TESTS "Build the GoogleTest suites" ON)
option(MTRF_BUILD_BENCH "Build the benchmarks" ON)

if(MTRF_SANITIZE AND MTRF_TSAN)
  message(FATAL_ERROR "MTRF_SANITIZE and MTRF_TSAN cannot be combined: pick one")
endif()

include(cmake/MtrfOptions.cmake)

find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(mujoco 2.2 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(OpenSSL REQUIRED)
include(cmake/FindLcmByName.cmake)
find_package(Java 17 REQUIRED COMPONENTS Development)
include(UseJava)

if(MTRF_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  enable_testing()
endif()
if(MTRF_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()

include(cmake/MtrfTesting.cmake)

add_subdirectory(robot_description)
add_subdirectory(lcmtypes)
add_subdirectory(hw)
add_subdirectory(safety)
add_subdirectory(rt_controller)
add_subdirectory(sim_bridge)
add_subdirectory(sim_robot)
add_subdirectory(host_learner)
if(MTRF_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(MTRF_BUILD_BENCH)
  add_subdirectory(bench)
endif()
