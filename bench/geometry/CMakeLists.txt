georeg_bench(geometry SOURCES geometry_bench.cpp DEPS georeg::geometry)
target_link_libraries(bench_geometry PRIVATE Ceres::ceres)
