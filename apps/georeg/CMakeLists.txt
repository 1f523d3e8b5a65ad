# The georeg CLI: thin; one cmd_<name>.cpp per subcommand.
file(GLOB GEOREG_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(georeg ${GEOREG_CLI_SOURCES})
target_compile_options(georeg PRIVATE ${GEOREG_WARNINGS})
target_include_directories(georeg PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# Modules the CLI calls; each module folder adds itself to GEOREG_CLI_MODULES.
set(GEOREG_CLI_DEPS georeg::common georeg::sensors Ceres::ceres GDAL::GDAL PROJ::proj CLI11::CLI11)
foreach(m geometry geo io bag model surfel filter odometry georef graph sim eval pipeline report)
  if(TARGET georeg_${m})
    list(APPEND GEOREG_CLI_DEPS georeg::${m})
  endif()
endforeach()
target_link_libraries(georeg PRIVATE ${GEOREG_CLI_DEPS})
