georeg_test(common SOURCES error_test.cpp DEPS georeg::common)
