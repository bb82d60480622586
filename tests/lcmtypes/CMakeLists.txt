mtrf_add_gtest(lcmtypes_tests
  SOURCES
    round_trip_test.cpp
    wire_schema_test.cpp
    action_test.cpp
    command_test.cpp
    joint_state_test.cpp
    observation_test.cpp
    controller_status_test.cpp
    safety_event_test.cpp
    mocap_test.cpp
    sim_command_test.cpp
    training_stats_test.cpp
  LIBS mtrf::lcmtypes
  LABELS unit)

# Separate executable: it replaces global operator new to measure the largest allocation.
mtrf_add_gtest(lcmtypes_decode_robustness_tests
  SOURCES decode_robustness_test.cpp largest_allocation.cpp
  LIBS mtrf::lcmtypes
  LABELS unit fuzz)
