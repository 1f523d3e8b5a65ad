# CRS handling with PROJ: srsName parsing, GNSS <-> projected CRS, geoid
# heights, world <-> map ([P] III-C). Sources are every .cpp in this folder.
file(GLOB GEOREG_GEO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
georeg_module(geo
  SOURCES ${GEOREG_GEO_SOURCES}
  PUBLIC_DEPS georeg::common
  PRIVATE_DEPS PROJ::proj)
