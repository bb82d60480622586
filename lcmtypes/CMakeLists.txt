# lcmtypes: the message contract (msg/*.lcm), the generated C++ headers and Java types jar (both
# in the build tree only), and the per-message construction/validation layer (mtrf::lcmtypes).

file(GLOB MTRF_LCM_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/msg/*.lcm)
list(SORT MTRF_LCM_FILES)
set(gen_dir ${CMAKE_CURRENT_BINARY_DIR}/generated)

set(gen_cpp)
set(gen_java)
foreach(lcm_file ${MTRF_LCM_FILES})
  get_filename_component(type_name ${lcm_file} NAME_WE)
  list(APPEND gen_cpp ${gen_dir}/cpp/mtrf/${type_name}.hpp)
  list(APPEND gen_java ${gen_dir}/java/mtrf/${type_name}.java)
endforeach()

add_custom_command(
  OUTPUT ${gen_cpp} ${gen_java}
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${gen_dir}
  COMMAND ${LCM_GEN_EXECUTABLE} --cpp --cpp-std c++11 --cpp-hpath ${gen_dir}/cpp ${MTRF_LCM_FILES}
  COMMAND ${LCM_GEN_EXECUTABLE} --java --jpath ${gen_dir}/java ${MTRF_LCM_FILES}
  DEPENDS ${MTRF_LCM_FILES}
  COMMENT "lcm-gen: C++ (c++11) and Java for ${CMAKE_CURRENT_SOURCE_DIR}/msg"
  VERBATIM)
add_custom_target(mtrf_lcmtypes_generate DEPENDS ${gen_cpp} ${gen_java})

# Generated headers only. SYSTEM: lcm-gen's code does not pass our warning flags.
add_library(mtrf_lcmtypes_generated INTERFACE)
add_dependencies(mtrf_lcmtypes_generated mtrf_lcmtypes_generate)
target_include_directories(mtrf_lcmtypes_generated SYSTEM INTERFACE ${gen_dir}/cpp)
target_link_libraries(mtrf_lcmtypes_generated INTERFACE lcm::lcm)

add_library(mtrf_lcmtypes
  src/wire_schema.cpp
  src/joint_state.cpp
  src/observation.cpp
  src/action.cpp
  src/command.cpp
  src/controller_status.cpp
  src/safety_event.cpp
  src/mocap.cpp
  src/sim_command.cpp
  src/training_stats.cpp
  src/auth.cpp)
add_library(mtrf::lcmtypes ALIAS mtrf_lcmtypes)
target_include_directories(mtrf_lcmtypes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(mtrf_lcmtypes PUBLIC mtrf_lcmtypes_generated PRIVATE OpenSSL::Crypto mtrf::options)

# Java types jar for lcm-spy and Java tools: <build>/java/mtrf_lcmtypes.jar.
add_jar(mtrf_lcmtypes_jar
  SOURCES ${gen_java}
  INCLUDE_JARS ${LCM_JAR}
  OUTPUT_NAME mtrf_lcmtypes
  OUTPUT_DIR ${PROJECT_BINARY_DIR}/java)
add_dependencies(mtrf_lcmtypes_jar mtrf_lcmtypes_generate)
# Scripts (scripts/lcm-spy) read the jar path from here.
set(MTRF_LCMTYPES_JAR ${PROJECT_BINARY_DIR}/java/mtrf_lcmtypes.jar CACHE INTERNAL "types jar")
