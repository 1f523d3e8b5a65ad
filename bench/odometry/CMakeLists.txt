# Odometry benchmarks on synthetic OS-0-128-like scans (128 x 1024, the analytic
# street world of tests/odometry/synthetic_world.h). The flight figure of
# BENCHMARKS.md (campus, 166 s) comes from `georeg odometry` itself.
if(TARGET georeg_odometry)
  georeg_bench(odometry SOURCES odometry_bench.cpp DEPS georeg::odometry benchmark::benchmark_main)
  target_include_directories(bench_odometry PRIVATE ${PROJECT_SOURCE_DIR}/tests)
endif()
