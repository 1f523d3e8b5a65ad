# Georef figures (issue 6): Google Benchmark of one local map's grid search and
# one s_W evaluation, and georeg_refine_eval (refined_gnss.csv vs the simulated
# truth; reads whole flights, see BENCHMARKS.md for the commands).
georeg_bench(georef SOURCES georef_bench.cpp DEPS georeg::georef)
target_include_directories(bench_georef PRIVATE ${PROJECT_SOURCE_DIR}/tests)
add_executable(georeg_refine_eval refine_eval.cpp ${PROJECT_SOURCE_DIR}/bench/process_setup.cpp)
target_compile_options(georeg_refine_eval PRIVATE ${GEOREG_WARNINGS})
target_link_libraries(georeg_refine_eval PRIVATE georeg::georef georeg::io georeg::odometry georeg::model)
