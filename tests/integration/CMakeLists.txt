# Integration tests: real processes (sim_bridge, rt_controller) over real transports (shared-memory
# buses, UDP multicast), inside a private network namespace (scripts/netns-run).
add_executable(sim_in_the_loop_tests sim_in_the_loop_test.cpp)
target_link_libraries(sim_in_the_loop_tests PRIVATE mtrf::lcmtypes mtrf::robot_bindings GTest::gtest
                                                    GTest::gtest_main mtrf::options)
target_compile_definitions(sim_in_the_loop_tests PRIVATE
  MTRF_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  MTRF_SIM_BRIDGE="$<TARGET_FILE:sim_bridge>"
  MTRF_RT_CONTROLLER="$<TARGET_FILE:rt_controller>")
add_dependencies(sim_in_the_loop_tests sim_bridge rt_controller)
add_test(NAME SimInTheLoop.LockstepHomesFollowsActionsHoldsAndFaultsWhenTheSimDies
         COMMAND ${PROJECT_SOURCE_DIR}/scripts/netns-run $<TARGET_FILE:sim_in_the_loop_tests>)
set_tests_properties(SimInTheLoop.LockstepHomesFollowsActionsHoldsAndFaultsWhenTheSimDies
                     PROPERTIES LABELS "integration;fault" TIMEOUT 120)

add_executable(sim_faults_tests sim_faults_test.cpp)
target_link_libraries(sim_faults_tests PRIVATE mtrf::lcmtypes mtrf::robot_bindings GTest::gtest GTest::gtest_main
                                               mtrf::options)
target_compile_definitions(sim_faults_tests PRIVATE
  MTRF_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  MTRF_SIM_BRIDGE="$<TARGET_FILE:sim_bridge>"
  MTRF_RT_CONTROLLER="$<TARGET_FILE:rt_controller>")
add_dependencies(sim_faults_tests sim_bridge rt_controller)
add_test(NAME SimFaults.InjectedFaultsGetTheDocumentedReactionAndRecover
         COMMAND ${PROJECT_SOURCE_DIR}/scripts/netns-run $<TARGET_FILE:sim_faults_tests>)
set_tests_properties(SimFaults.InjectedFaultsGetTheDocumentedReactionAndRecover
                     PROPERTIES LABELS "integration;fault" TIMEOUT 300)

add_executable(lockstep_determinism_tests lockstep_determinism_test.cpp)
target_link_libraries(lockstep_determinism_tests PRIVATE mtrf::lcmtypes mtrf::robot_bindings GTest::gtest
                                                         GTest::gtest_main mtrf::options)
target_compile_definitions(lockstep_determinism_tests PRIVATE
  MTRF_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  MTRF_SIM_BRIDGE="$<TARGET_FILE:sim_bridge>"
  MTRF_RT_CONTROLLER="$<TARGET_FILE:rt_controller>")
add_dependencies(lockstep_determinism_tests sim_bridge rt_controller)
add_test(NAME LockstepDeterminism.SameSeedAndActionsGiveBitIdenticalJointTrajectories
         COMMAND ${PROJECT_SOURCE_DIR}/scripts/netns-run $<TARGET_FILE:lockstep_determinism_tests>)
set_tests_properties(LockstepDeterminism.SameSeedAndActionsGiveBitIdenticalJointTrajectories
                     PROPERTIES LABELS "integration" TIMEOUT 120)
