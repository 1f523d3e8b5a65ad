# Tests mirror src/georeg/: tests/<module>/ holds the suite of that module.
foreach(module common geometry geo sensors io bag model surfel filter odometry georef graph sim eval pipeline report apps)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
