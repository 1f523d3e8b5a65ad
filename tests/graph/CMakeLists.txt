# Graph suite: residual Jacobians against finite differences, gauge rank,
# recovery of synthetic flights, anchor initialisation, loop gate, GNSS outliers, bad input.
file(GLOB GEOREG_GRAPH_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
georeg_test(graph SOURCES ${GEOREG_GRAPH_TESTS} DEPS georeg::graph georeg::odometry)
