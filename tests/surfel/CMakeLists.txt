georeg_test(surfel
  SOURCES surfel_map_test.cpp
  DEPS georeg::surfel)
