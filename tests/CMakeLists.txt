# Tests mirror the component folders (STYLE.md §5). Each sub-folder registers its own executables
# with mtrf_add_gtest (cmake/MtrfTesting.cmake).
foreach(component robot_description lcmtypes hw safety rt_controller sim_bridge host_learner integration)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${component}/CMakeLists.txt)
    add_subdirectory(${component})
  endif()
endforeach()
