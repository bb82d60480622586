# Tests of rt_controller (STYLE.md §5: one test file per source file it specifies).

# ---- Trajectory limiter (rt_controller/include/mtrf/rt_controller/limiter.hpp) ---------------
# Header-only; the include directory is added directly so these tests build before (and
# independently of) the mtrf_rt_controller target.
mtrf_add_gtest(rt_limiter_tests SOURCES limiter_test.cpp LABELS unit)
target_include_directories(rt_limiter_tests PRIVATE ${PROJECT_SOURCE_DIR}/rt_controller/include)
# Counts heap allocations by replacing the global operator new: its own executable.
mtrf_add_gtest(rt_limiter_alloc_tests SOURCES limiter_alloc_test.cpp LABELS unit)
target_include_directories(rt_limiter_alloc_tests PRIVATE
                           ${PROJECT_SOURCE_DIR}/rt_controller/include)
# ---- end trajectory limiter --------------------------------------------------------------------

# ---- RT infrastructure, configuration check, controller (lead) ---------------------------------
mtrf_add_gtest(rt_infrastructure_tests
  SOURCES spsc_test.cpp cycle_stats_test.cpp inbound_test.cpp deadline_clock_test.cpp
          service_notify_test.cpp
  LIBS mtrf::rt_controller
  LABELS unit)
add_test(NAME RtController.CheckConfigAcceptsTheDefaultThreeBusLayout
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_config_test.sh $<TARGET_FILE:rt_controller>
                 ${PROJECT_SOURCE_DIR}/config/robots/dhand_sawyer.yaml 0 "verdict: ok")
add_test(NAME RtController.CheckConfigRefusesAllJointsOnOneClassicBus
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_config_test.sh $<TARGET_FILE:rt_controller>
                 ${CMAKE_CURRENT_SOURCE_DIR}/configs/dhand_sawyer_one_classic_bus.yaml 1
                 "bus 'all'")
add_test(NAME RtController.CheckConfigRefusesAHomePoseOutsideTheWorkspaceBox
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_config_test.sh $<TARGET_FILE:rt_controller>
                 ${CMAKE_CURRENT_SOURCE_DIR}/configs/pincer_home_outside_box.yaml 1
                 "y outside -0.100 .. 0.250 m")
set_tests_properties(RtController.CheckConfigAcceptsTheDefaultThreeBusLayout
                     RtController.CheckConfigRefusesAllJointsOnOneClassicBus
                     RtController.CheckConfigRefusesAHomePoseOutsideTheWorkspaceBox
                     PROPERTIES LABELS unit TIMEOUT 30)
mtrf_add_gtest(rt_controller_tests
  SOURCES controller_test.cpp
  LIBS mtrf::rt_controller mtrf::sim_bridge
  LABELS unit)
# Counts allocations by replacing the global operator new: its own executable.
mtrf_add_gtest(rt_controller_allocation_tests
  SOURCES controller_allocation_test.cpp allocation_counter.cpp
  LIBS mtrf::rt_controller mtrf::sim_bridge
  LABELS unit)
mtrf_add_gtest(rt_kinematics_tests
  SOURCES kinematic_model_test.cpp
  LIBS mtrf::rt_controller
  LABELS unit)
set_source_files_properties(kinematic_model_test.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
