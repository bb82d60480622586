# sim_bridge: MuJoCo plays the robot (DESIGN.md §8). The virtual motor firmware implements the motor
# side of docs/can_protocol.md on any hw::Bus.
add_library(mtrf_sim_bridge
  src/virtual_firmware.cpp)
add_library(mtrf::sim_bridge ALIAS mtrf_sim_bridge)
target_include_directories(mtrf_sim_bridge PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mtrf_sim_bridge PUBLIC mtrf::hw PRIVATE mtrf::options)
