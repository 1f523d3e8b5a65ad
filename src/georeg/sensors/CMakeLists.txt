georeg_module(sensors
  SOURCES point_cloud.cpp imu_preintegration.cpp
  PUBLIC_DEPS georeg::common georeg::geometry)
