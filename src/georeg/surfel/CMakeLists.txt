georeg_module(surfel
  SOURCES surfel_map.cpp
  PUBLIC_DEPS georeg::common TBB::tbb)
