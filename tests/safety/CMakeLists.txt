mtrf_add_gtest(safety_tests
  SOURCES mode_machine_test.cpp watchdogs_test.cpp limits_test.cpp
  LIBS mtrf::safety
  LABELS unit)
