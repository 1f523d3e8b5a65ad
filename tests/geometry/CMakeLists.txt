# Geometry suite: SO(3)/SE(3) against finite differences, spline Jacobians and
# fit, alignment with noise and outliers. Ceres only for its Jet type.
file(GLOB GEOREG_GEOMETRY_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
georeg_test(geometry SOURCES ${GEOREG_GEOMETRY_TESTS} DEPS georeg::geometry)
if(TARGET test_geometry)
  target_link_libraries(test_geometry PRIVATE Ceres::ceres)
endif()
