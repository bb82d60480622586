# safety: modes, fault codes, limits and watchdogs (docs/design.md §6). Knows nothing of the other
# components: the controller fills these types from the robot description.
add_library(mtrf_safety
  src/types.cpp
  src/mode_machine.cpp
  src/watchdogs.cpp
  src/limits.cpp)
add_library(mtrf::safety ALIAS mtrf_safety)
target_include_directories(mtrf_safety PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mtrf_safety PRIVATE mtrf::options)
