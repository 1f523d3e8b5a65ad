# One Google Benchmark executable per module that has one (bench/<module>/).
foreach(module geometry io model surfel filter odometry georef graph sim)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
