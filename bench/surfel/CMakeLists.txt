georeg_bench(surfel SOURCES surfel_bench.cpp DEPS georeg::surfel)
target_include_directories(bench_surfel PRIVATE ${PROJECT_SOURCE_DIR}/tests)
