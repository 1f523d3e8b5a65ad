# The flight-side tests link the simulator, which needs its world side
# (ray caster, city generator); without those sources the suite is skipped.
if(NOT EXISTS ${PROJECT_SOURCE_DIR}/src/georeg/sim/raycaster.cpp)
  message(STATUS "georeg: sim world sources missing; test_sim skipped")
  return()
endif()
file(GLOB GEOREG_SIM_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
georeg_test(sim SOURCES ${GEOREG_SIM_TESTS} DEPS georeg::sim)
