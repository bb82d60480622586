# mtrf_add_gtest(<name> SOURCES <files...> LIBS <targets...> [LABELS <label>] [TIMEOUT <s>])
# Builds one GoogleTest executable and registers each of its tests with CTest. Labels let a user run
# a slice: `ctest -L unit`, `ctest -L integration`, `ctest -L fault`.
function(mtrf_add_gtest name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main mtrf::options)
  # Test helpers shared between components: "support/..." (tests/support/).
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE MTRF_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             MTRF_BINARY_DIR="${PROJECT_BINARY_DIR}")
  if(NOT ARG_LABELS)
    set(ARG_LABELS unit)
  endif()
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 120)
  endif()
  # gtest_discover_tests (CMake 3.25) writes PROPERTIES values unquoted into its generated file,
  # so a label list would turn into stray property names: one label per executable.
  list(LENGTH ARG_LABELS n_labels)
  if(n_labels GREATER 1)
    message(FATAL_ERROR "mtrf_add_gtest(${name}): one label only (got ${ARG_LABELS})")
  endif()
  gtest_discover_tests(${name} PROPERTIES LABELS "${ARG_LABELS}" TIMEOUT ${ARG_TIMEOUT}
                       DISCOVERY_TIMEOUT 60)
endfunction()
