georeg_test(surfel
  SOURCES
    surfel_map_test.cpp
    factor_test.cpp
    registration_test.cpp
    plane_balance_test.cpp
  DEPS georeg::surfel)
