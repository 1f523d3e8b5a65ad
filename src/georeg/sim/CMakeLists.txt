# Simulator (DESIGN.md §7): synthetic city and model files, the true world,
# LiDAR ray casting (Embree), IMU, GNSS, scenarios. Sources are every .cpp in
# this folder (two engineers work here at once; keep it a glob).
file(GLOB GEOREG_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
set(GEOREG_SIM_PUBLIC_DEPS georeg::common georeg::sensors georeg::model)
foreach(dep geometry io geo)
  if(TARGET georeg_${dep})
    list(APPEND GEOREG_SIM_PUBLIC_DEPS georeg::${dep})
  endif()
endforeach()
georeg_module(sim
  SOURCES ${GEOREG_SIM_SOURCES}
  PUBLIC_DEPS ${GEOREG_SIM_PUBLIC_DEPS}
  PRIVATE_DEPS embree GDAL::GDAL TBB::tbb nlohmann_json::nlohmann_json)
