# sim_bridge: MuJoCo plays the robot (docs/design.md §8). The virtual motor firmware implements the motor
# side of docs/can_protocol.md on any hw::Bus; Simulation drives a MuJoCo scene with it.
add_library(mtrf_sim_bridge
  src/fault_schedule.cpp
  src/faulty_bus.cpp
  src/mocap_bodies.cpp
  src/mocap_emulator.cpp
  src/plant.cpp
  src/sim_commands.cpp
  src/simulation.cpp
  src/virtual_firmware.cpp)
add_library(mtrf::sim_bridge ALIAS mtrf_sim_bridge)
target_include_directories(mtrf_sim_bridge PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mtrf_sim_bridge
  PUBLIC mtrf::hw mtrf::robot_description mtrf::lcmtypes mujoco::mujoco
  PRIVATE mtrf::robot_bindings yaml-cpp mtrf::options)

add_executable(sim_bridge src/main.cpp)
target_link_libraries(sim_bridge PRIVATE mtrf::sim_bridge mtrf::robot_bindings mtrf::lcmtypes CLI11::CLI11 mtrf::options)
set_target_properties(sim_bridge PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

# Offscreen rendering of a run from its LCM log (GLFW context; xvfb-run on headless machines).
find_package(glfw3 REQUIRED)
add_executable(sim_render tools/sim_render.cpp)
target_link_libraries(sim_render PRIVATE mtrf::sim_bridge mtrf::robot_bindings mtrf::lcmtypes glfw CLI11::CLI11 mtrf::options)
set_target_properties(sim_render PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
