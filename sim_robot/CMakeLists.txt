# sim_robot: the simulated robot in the learning host's process (README.md in this folder): the
# unchanged controller (rt_controller) and the simulated plant (sim_bridge) in lockstep on one
# thread, reached by the host over in-memory LCM.
add_library(mtrf_sim_robot src/in_process_robot.cpp)
add_library(mtrf::sim_robot ALIAS mtrf_sim_robot)
target_include_directories(mtrf_sim_robot PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mtrf_sim_robot
  PUBLIC mtrf::robot_description mtrf::sim_bridge mtrf::lcmtypes Threads::Threads
  PRIVATE mtrf::rt_controller mtrf::hw mtrf::robot_bindings mtrf::options)
