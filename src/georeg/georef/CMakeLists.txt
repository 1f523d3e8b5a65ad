# Georeferenced local alignment ([P] III-C, III-D). Sources: every .cpp here.
file(GLOB GEOREG_GEOREF_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
georeg_module(georef
  SOURCES ${GEOREG_GEOREF_SOURCES}
  PUBLIC_DEPS georeg::common georeg::geometry georeg::sensors georeg::model georeg::surfel georeg::geo georeg::io georeg::odometry
  PRIVATE_DEPS TBB::tbb)
