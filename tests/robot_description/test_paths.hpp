// Paths of the files the robot_description tests read (MTRF_SOURCE_DIR: cmake/MtrfTesting.cmake).
#pragma once

#include <fstream>
#include <sstream>
#include <string>

namespace mtrf::robot::testing {

inline std::string source_path(const std::string& relative) {
  return std::string(MTRF_SOURCE_DIR) + "/" + relative;
}

inline std::string broken_fixture(const std::string& name) {
  return source_path("tests/robot_description/broken/" + name + ".yaml");
}

inline std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace mtrf::robot::testing
