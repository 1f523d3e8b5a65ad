# io benchmarks: every *_bench.cpp here goes into bench_io (two engineers share the folder).
file(GLOB GEOREG_IO_BENCH CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
if(GEOREG_IO_BENCH AND TARGET georeg_io)
  georeg_bench(io SOURCES ${GEOREG_IO_BENCH} DEPS georeg::io benchmark::benchmark_main)
endif()
