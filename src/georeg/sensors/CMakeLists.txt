georeg_module(sensors
  SOURCES point_cloud.cpp
  PUBLIC_DEPS georeg::common)
