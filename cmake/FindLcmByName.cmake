# LCM 1.3.1 on Debian ships a pkg-config file that needs glib's dev files; we link the library by
# name instead (docs/design.md §3) and expose it as the imported target lcm::lcm.
find_library(LCM_LIBRARY NAMES lcm REQUIRED)
find_path(LCM_INCLUDE_DIR NAMES lcm/lcm-cpp.hpp REQUIRED)
find_program(LCM_GEN_EXECUTABLE NAMES lcm-gen REQUIRED)
find_file(LCM_JAR NAMES lcm.jar PATHS /usr/share/java REQUIRED NO_DEFAULT_PATH)
if(NOT TARGET lcm::lcm)
  add_library(lcm::lcm UNKNOWN IMPORTED)
  set_target_properties(lcm::lcm PROPERTIES IMPORTED_LOCATION "${LCM_LIBRARY}"
                                            INTERFACE_INCLUDE_DIRECTORIES "${LCM_INCLUDE_DIR}")
endif()
message(STATUS "LCM: ${LCM_LIBRARY}, lcm-gen ${LCM_GEN_EXECUTABLE}, jar ${LCM_JAR}")
