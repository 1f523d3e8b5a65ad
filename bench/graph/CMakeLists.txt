georeg_bench(graph SOURCES graph_bench.cpp DEPS georeg::graph)
target_include_directories(bench_graph PRIVATE ${PROJECT_SOURCE_DIR}/tests)
# Flight figures of `georeg optimize` (issue 7): RMSE of both trajectories and
# of raw GNSS against truth/ of a simulated dataset. Not a Google Benchmark.
add_executable(georeg_optimize_eval optimize_eval.cpp ${PROJECT_SOURCE_DIR}/bench/process_setup.cpp)
target_compile_options(georeg_optimize_eval PRIVATE ${GEOREG_WARNINGS})
target_link_libraries(georeg_optimize_eval PRIVATE georeg::graph georeg::io nlohmann_json::nlohmann_json)
