georeg_test(bag SOURCES point_cloud2_test.cpp import_bag_test.cpp DEPS georeg::bag georeg::geo)
