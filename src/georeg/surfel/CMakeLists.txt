georeg_module(surfel
  SOURCES
    surfel_map.cpp
    factor.cpp
    robust_kernel.cpp
    association.cpp
    reduction.cpp
    plane_balance.cpp
    optimizer.cpp
    result.cpp
    registration.cpp
  PUBLIC_DEPS georeg::common georeg::geometry TBB::tbb)
