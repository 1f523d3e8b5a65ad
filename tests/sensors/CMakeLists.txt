georeg_test(sensors SOURCES point_cloud_test.cpp DEPS georeg::sensors)
