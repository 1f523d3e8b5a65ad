# File formats and the dataset folder. Sources are every .cpp in this folder
# (two engineers work here at once; keep it a glob).
file(GLOB GEOREG_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
georeg_module(io
  SOURCES ${GEOREG_IO_SOURCES}
  PUBLIC_DEPS georeg::common georeg::sensors yaml-cpp
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
