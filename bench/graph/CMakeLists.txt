georeg_bench(graph SOURCES graph_bench.cpp DEPS georeg::graph)
target_include_directories(bench_graph PRIVATE ${PROJECT_SOURCE_DIR}/tests)
