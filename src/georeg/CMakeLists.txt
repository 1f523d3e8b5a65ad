# Modules, from the math up to the pipeline (docs/architecture.md).
# A module folder takes part in the build once it has a CMakeLists.txt.
foreach(module common geometry sensors geo io bag surfel model filter odometry georef graph sim eval pipeline report)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
