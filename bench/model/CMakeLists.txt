# model benchmarks: every *_bench.cpp here goes into bench_model (two engineers share the folder).
file(GLOB GEOREG_MODEL_BENCH CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
if(GEOREG_MODEL_BENCH AND TARGET georeg_model)
  georeg_bench(model SOURCES ${GEOREG_MODEL_BENCH} DEPS georeg::model benchmark::benchmark_main)
endif()
