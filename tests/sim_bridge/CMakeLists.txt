# Tests of sim_bridge/ and of the MuJoCo models it runs (docs/design.md §8, issue 5).

# --- models (issue 5, "Models"): models/, docs/models.md -----------------------------------------
# Every MJCF under models/ loads warning-free in MuJoCo 2.2.2, agrees with config/robots/*.yaml and
# survives 10 s of passive physics per scene.

mtrf_add_gtest(sim_models_tests
  SOURCES models_test.cpp
  LIBS mujoco::mujoco mtrf::robot_description mtrf::sim_bridge
  LABELS unit
  TIMEOUT 300)
# --- end models ----------------------------------------------------------------------------------

# --- sim_bridge components (lead) ----------------------------------------------------------------
mtrf_add_gtest(sim_bridge_tests
  SOURCES mocap_emulator_test.cpp mocap_bodies_test.cpp faulty_bus_test.cpp virtual_firmware_test.cpp fault_schedule_test.cpp
  LIBS mtrf::sim_bridge mtrf::robot_bindings
  LABELS unit)

# The arm's holding brakes on a power cut, in the hand-arm robot's MuJoCo scene.
mtrf_add_gtest(sim_holding_brake_tests
  SOURCES holding_brake_test.cpp
  LIBS mtrf::sim_bridge mtrf::robot_bindings mtrf::robot_description
  LABELS unit)

add_executable(sim_render_tests sim_render_test.cpp)
target_link_libraries(sim_render_tests PRIVATE mtrf::lcmtypes mtrf::robot_bindings GTest::gtest GTest::gtest_main mtrf::options)
target_compile_definitions(sim_render_tests PRIVATE MTRF_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                    MTRF_SIM_RENDER="$<TARGET_FILE:sim_render>")
add_dependencies(sim_render_tests sim_render)
add_test(NAME SimRender.RendersAFilmStripAndVideoFromAnLcmLog COMMAND sim_render_tests)
set_tests_properties(SimRender.RendersAFilmStripAndVideoFromAnLcmLog PROPERTIES LABELS integration TIMEOUT 120)
