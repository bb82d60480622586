# The soak (scripts/soak): a random fault schedule and the judging of a run from its LCM
# log and run folder. The rules live in one library (fault_plan + judge), unit-tested by
# soak_tests; soak_tool is what scripts/soak runs (plan, judge, dump).

add_library(mtrf_soak STATIC fault_plan.cpp judge.cpp log_reader.cpp sim_time.cpp)
target_include_directories(mtrf_soak PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mtrf_soak PUBLIC mtrf::lcmtypes mtrf::robot_description mtrf::safety mtrf::hw yaml-cpp
                                PRIVATE mtrf::options)

add_executable(soak_tool soak_tool.cpp)
target_link_libraries(soak_tool PRIVATE mtrf_soak mtrf::host mtrf::sac mtrf::robot_description
                                        CLI11::CLI11 yaml-cpp mtrf::options)
set_target_properties(soak_tool PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

mtrf_add_gtest(soak_tests
  SOURCES fault_plan_test.cpp judge_test.cpp sim_time_test.cpp
  LIBS mtrf_soak mtrf::sim_bridge mtrf::robot_description
  LABELS unit)
