georeg_test(sensors SOURCES point_cloud_test.cpp imu_preintegration_test.cpp DEPS georeg::sensors)
