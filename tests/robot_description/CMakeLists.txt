# Specifies robot_description/: the shipped robot files load, every broken fixture under broken/
# is rejected with the exact message a user would read, and the helpers compute what they promise.
mtrf_add_gtest(robot_description_test
  SOURCES description_test.cpp loader_test.cpp shipped_configs_test.cpp
  LIBS mtrf::robot_description
  LABELS unit)
