file(GLOB GEOREG_SIM_BENCH CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(TARGET georeg_sim AND GEOREG_SIM_BENCH AND EXISTS ${PROJECT_SOURCE_DIR}/src/georeg/sim/raycaster.cpp)
  georeg_bench(sim SOURCES ${GEOREG_SIM_BENCH} DEPS georeg::sim)
endif()
