georeg_test(eval SOURCES trajectory_error_test.cpp table_one_test.cpp DEPS georeg::eval georeg::io)
