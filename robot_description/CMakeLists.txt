# Robot description: YAML schema, validating loader and plain-data structs (README.md here).
# The lowest layer: yaml-cpp and the standard library only.
add_library(mtrf_robot_description
  src/description.cpp
  src/loader.cpp
  src/yaml_reader.cpp)
add_library(mtrf::robot_description ALIAS mtrf_robot_description)
target_include_directories(mtrf_robot_description
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(mtrf_robot_description PRIVATE yaml-cpp mtrf::options)
target_compile_features(mtrf_robot_description PUBLIC cxx_std_20)

# Bindings: the description as hw, safety and lcmtypes see it (bindings/). A separate target so
# the loader itself stays at the bottom of the dependency graph.
add_library(mtrf_robot_bindings bindings/src/bindings.cpp)
add_library(mtrf::robot_bindings ALIAS mtrf_robot_bindings)
target_include_directories(mtrf_robot_bindings PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/bindings/include)
target_link_libraries(mtrf_robot_bindings
  PUBLIC mtrf::robot_description mtrf::hw mtrf::safety mtrf::lcmtypes
  PRIVATE mtrf::options)
