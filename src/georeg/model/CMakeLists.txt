# Model readers and builders ([P] III-A). Sources are every .cpp in this folder.
# Xerces-C (libcitygml's parser) is linked directly so the reader can catch
# its SAXParseException and report the line of malformed XML.
find_package(XercesC REQUIRED)
file(GLOB GEOREG_MODEL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
georeg_module(model
  SOURCES ${GEOREG_MODEL_SOURCES}
  PUBLIC_DEPS georeg::common georeg::sensors
  PRIVATE_DEPS citygml::citygml XercesC::XercesC nlohmann_json::nlohmann_json GDAL::GDAL CGAL::CGAL TBB::tbb)
if(TARGET georeg_surfel)
  target_link_libraries(georeg_model PUBLIC georeg::surfel)
endif()
if(TARGET georeg_geo)
  target_link_libraries(georeg_model PUBLIC georeg::geo)
endif()
# model_builder reads ALS roof points with io's LAS reader; model_cache writes
# the optional sample cloud with io's PLY/LAS writers.
if(TARGET georeg_io)
  target_link_libraries(georeg_model PRIVATE georeg::io)
endif()
