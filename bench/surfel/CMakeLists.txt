georeg_bench(surfel SOURCES surfel_bench.cpp DEPS georeg::surfel)
target_include_directories(bench_surfel PRIVATE ${PROJECT_SOURCE_DIR}/tests)
# Registration basin of local maps against the model surfel map on a simulated
# flight, and the time of one registration (issue 5; see BENCHMARKS.md).
if(TARGET georeg_georef)
  add_executable(georeg_basin_eval basin_eval.cpp ${PROJECT_SOURCE_DIR}/bench/process_setup.cpp)
  target_compile_options(georeg_basin_eval PRIVATE ${GEOREG_WARNINGS})
  target_link_libraries(georeg_basin_eval PRIVATE georeg::georef georeg::io georeg::odometry georeg::model TBB::tbb)
endif()
