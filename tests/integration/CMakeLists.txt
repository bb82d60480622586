# Integration tests: real processes (sim_bridge, rt_controller) over real transports (shared-memory
# buses, UDP multicast), each run inside its own private network and /dev/shm namespace
# (scripts/netns-run), so they never meet each other or the host network.

# mtrf_add_process_test(<exe> <source> <ctest name> <labels> <timeout s>)
function(mtrf_add_process_test exe source test_name labels timeout)
  add_executable(${exe} ${source})
  target_link_libraries(${exe} PRIVATE mtrf::lcmtypes mtrf::robot_bindings GTest::gtest
                                       GTest::gtest_main mtrf::options)
  target_include_directories(${exe} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${exe} PRIVATE
    MTRF_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    MTRF_SIM_BRIDGE="$<TARGET_FILE:sim_bridge>"
    MTRF_RT_CONTROLLER="$<TARGET_FILE:rt_controller>"
    MTRF_HOST_LEARNER="$<TARGET_FILE:host_learner>")
  add_dependencies(${exe} sim_bridge rt_controller host_learner)
  add_test(NAME ${test_name} COMMAND ${PROJECT_SOURCE_DIR}/scripts/netns-run $<TARGET_FILE:${exe}>)
  set_tests_properties(${test_name} PROPERTIES LABELS "${labels}" TIMEOUT ${timeout})
endfunction()

mtrf_add_process_test(sim_in_the_loop_tests sim_in_the_loop_test.cpp
  SimInTheLoop.LockstepHomesFollowsActionsHoldsAndFaultsWhenTheSimDies "integration;fault" 120)
mtrf_add_process_test(sim_faults_tests sim_faults_test.cpp
  SimFaults.InjectedFaultsGetTheDocumentedReactionAndRecover "integration;fault" 300)
mtrf_add_process_test(lockstep_determinism_tests lockstep_determinism_test.cpp
  LockstepDeterminism.SameSeedAndActionsGiveBitIdenticalJointTrajectories integration 120)

# The in-process simulated robot: bit-identical to the three processes; pipelined training on it
# is deterministic and its telemetry is on the multicast group.
mtrf_add_process_test(in_process_robot_tests in_process_robot_test.cpp
  InProcessRobot.BitIdenticalToTheProcessesDeterministicTrainingTelemetryOnLcm integration 300)
target_link_libraries(in_process_robot_tests PRIVATE mtrf::host mtrf::host_in_process
                                                     mtrf::robot_description)

# A host with the wrong key (or none) is told so within a second (the controller's refusals).
mtrf_add_process_test(key_mismatch_tests key_mismatch_test.cpp
  KeyMismatch.TheHostSaysWrongKeyWithinASecondAndARightKeyStillStarts "integration;fault" 120)
target_link_libraries(key_mismatch_tests PRIVATE mtrf::host mtrf::robot_description)

# Training end to end: sim_bridge + rt_controller + host_learner train (issue 7).
mtrf_add_process_test(training_tests training_test.cpp
  Training.EndToEndRunsResumesAndFollowsTheTaskGraph integration 900)
target_link_libraries(training_tests PRIVATE mtrf::host mtrf::sac mtrf::robot_description yaml-cpp)

# Evaluation end to end: archived start states, restores through the controller, eval lines.
mtrf_add_process_test(eval_tests eval_test.cpp
  Evaluation.RestoresArchivedStartsSafelyAndReportsEveryRestore integration 300)
target_link_libraries(eval_tests PRIVATE mtrf::host mtrf::sac mtrf::robot_description yaml-cpp
                                         mujoco::mujoco)

# The paper's 2D pincer, its gates: a scripted host completes the cycle within a phase per task and
# takes the puck again from every wall and corner; a random action's step happens within its own
# policy step; saturated actions never fault.
mtrf_add_process_test(pincer_cycle_tests pincer_cycle_test.cpp
  PincerGates.ScriptedCycleStepWithinAPolicyStepSaturatedActionsSafe integration 300)
target_link_libraries(pincer_cycle_tests PRIVATE mtrf::host mtrf::robot_description)

# The arm pincer's drawer cycle is solvable through the family's own definitions; saturated actions
# never fault the pincer.
mtrf_add_process_test(pincer_arm_cycle_tests pincer_arm_cycle_test.cpp
  PincerCycle.ScriptedCycleAndSaturatedActionsStaySafe integration 300)
target_link_libraries(pincer_arm_cycle_tests PRIVATE mtrf::host mtrf::robot_description mtrf::rt_controller)

# Processes killed with real signals during training (issue 8).
mtrf_add_process_test(kill_tests kill_test.cpp
  Kill.HostControllerAndPowerCutKillsLoseNothingCommitted "integration;fault" 600)
target_link_libraries(kill_tests PRIVATE mtrf::host mtrf::sac yaml-cpp)

# Reliability and security (issue 8): thousands of bad ACTION/COMMAND datagrams against a RUNNING
# realtime controller with authentication on; the authentication switch and unsafe key files.
mtrf_add_process_test(bad_input_tests bad_input_test.cpp
  BadInput.RejectedByReasonNothingMovesDeadlinesKeptAuthAnnounced "integration;fault" 300)
# Realtime (deadlines are the point): never next to other tests on a 2-core machine.
set_tests_properties(BadInput.RejectedByReasonNothingMovesDeadlinesKeptAuthAnnounced
                     PROPERTIES RUN_SERIAL TRUE)

# scripts/run-sim restarts crashed processes (issue 8).
add_test(NAME Supervision.RunSimRestartsAKilledControllerAndHostAndCompletes
         COMMAND ${PROJECT_SOURCE_DIR}/scripts/netns-run ${CMAKE_CURRENT_SOURCE_DIR}/supervision_test.sh)
set_tests_properties(Supervision.RunSimRestartsAKilledControllerAndHostAndCompletes PROPERTIES
  LABELS "integration;fault" TIMEOUT 600 ENVIRONMENT "BUILD_DIR=${PROJECT_BINARY_DIR}"
  SKIP_REGULAR_EXPRESSION "SKIP:")

# The systemd units of the robot PC, the host and sim rigs verify clean (issue 8).
add_test(NAME SystemdUnits.VerifyCleanAndRestartOnFailure
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/systemd_units_test.sh)
set_tests_properties(SystemdUnits.VerifyCleanAndRestartOnFailure PROPERTIES
  LABELS unit TIMEOUT 60 ENVIRONMENT "BUILD_DIR=${PROJECT_BINARY_DIR}" SKIP_REGULAR_EXPRESSION "SKIP:")

# Lost and duplicated OBS/ACTION datagrams in lockstep training (issue 8): a relay between the
# host and the controller really drops and duplicates them on the way (tools/datagram_relay.cpp).
add_executable(datagram_relay tools/datagram_relay.cpp)
target_link_libraries(datagram_relay PRIVATE mtrf::lcmtypes CLI11::CLI11 mtrf::options)
mtrf_add_process_test(datagram_loss_tests datagram_loss_test.cpp
  DatagramLoss.LockstepTrainingRidesThroughDroppedAndDuplicatedObsAndActions "integration;fault" 120)
target_compile_definitions(datagram_loss_tests PRIVATE
  MTRF_DATAGRAM_RELAY="$<TARGET_FILE:datagram_relay>")
target_link_libraries(datagram_loss_tests PRIVATE mtrf::host mtrf::sac)
add_dependencies(datagram_loss_tests datagram_relay)

# The soak: scripts/soak's fault plan and judge (soak/), and 2-minute soaks with random faults
# that must end with no violation, no lost transition and every fault's reaction and recovery
# right: the arm pincer in realtime (never next to other tests), and the hand-arm robot on
# basketball in lockstep (2 minutes of robot time, about 20 s here).
add_subdirectory(soak)
add_test(NAME Soak.TwoMinutesOfRandomFaultsNoViolationNothingLostEveryReactionRight
         COMMAND ${PROJECT_SOURCE_DIR}/scripts/netns-run ${CMAKE_CURRENT_SOURCE_DIR}/soak_test.sh)
set_tests_properties(Soak.TwoMinutesOfRandomFaultsNoViolationNothingLostEveryReactionRight PROPERTIES
  LABELS "integration;soak" TIMEOUT 400 RUN_SERIAL TRUE ENVIRONMENT "BUILD_DIR=${PROJECT_BINARY_DIR}"
  SKIP_REGULAR_EXPRESSION "SKIP:")
add_test(NAME Soak.HandArmLockstepTwoMinutesOfRandomFaultsEveryReactionRight
         COMMAND ${PROJECT_SOURCE_DIR}/scripts/netns-run ${CMAKE_CURRENT_SOURCE_DIR}/soak_test.sh)
set_tests_properties(Soak.HandArmLockstepTwoMinutesOfRandomFaultsEveryReactionRight PROPERTIES
  LABELS "integration;soak" TIMEOUT 400
  ENVIRONMENT "BUILD_DIR=${PROJECT_BINARY_DIR};SOAK_FAMILY=basketball;SOAK_LOCKSTEP=1;SOAK_SEED=2"
  SKIP_REGULAR_EXPRESSION "SKIP:")

# The controller SIGKILLed while RUNNING in realtime: every motor latches its 25 ms command
# watchdog (from sim_bridge's report), a restarted controller reaches IDLE (issue 8).
mtrf_add_process_test(controller_kill_limp_tests controller_kill_limp_test.cpp
  ControllerKill.RealtimeMotorsGoLimpWithin25msOfTheLastCommandAndARestartReachesIdle
  "integration;fault" 120)
target_link_libraries(controller_kill_limp_tests PRIVATE mujoco::mujoco)
# Realtime timing under test (25 ms motor watchdog, a realtime restart): alone, so that the other
# tests' processes on the 2 cores do not add stalls to this VM's own (a restarted controller once
# met a deadline_miss under ctest -j2).
set_tests_properties(
  ControllerKill.RealtimeMotorsGoLimpWithin25msOfTheLastCommandAndARestartReachesIdle
  PROPERTIES RUN_SERIAL TRUE)

# A workspace FAULT (arm swung out of the box) resets into RECOVERING: a slow move into the box, then
# IDLE and a new session (docs/safety.md "Workspace recovery").
mtrf_add_process_test(workspace_recovery_tests workspace_recovery_test.cpp
  WorkspaceRecovery.AWorkspaceFaultResetsIntoASlowMoveIntoTheBoxThenIdleAndANewSessionRuns
  "integration;fault" 300)
target_link_libraries(workspace_recovery_tests PRIVATE mujoco::mujoco)

# scripts/reproduce --quick regenerates the results and performance tables and plots (issue 9).
add_test(NAME Reproduce.QuickRegeneratesEveryTableAndPlot
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/reproduce_test.sh)
# It runs the training processes itself (8 pincer runs, 2 at a time, and a short basketball run):
# alone, so that other tests' processes do not share its 2 cores. Every run resets a FAULT the
# policy caused (run-sim's default since one of its runs once ended on a velocity_limit FAULT).
set_tests_properties(Reproduce.QuickRegeneratesEveryTableAndPlot PROPERTIES
  LABELS "integration;results" TIMEOUT 1500 ENVIRONMENT "BUILD_DIR=${PROJECT_BINARY_DIR}"
  RUN_SERIAL TRUE)
