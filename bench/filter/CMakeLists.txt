# Filter figures (issue 5): precision / recall of the geometric filter against
# simulated labels and its time per scan, on dataset folders (georeg simulate).
# Not a Google Benchmark: it reads whole flights; see BENCHMARKS.md for the command.
if(TARGET georeg_filter AND TARGET georeg_io)
  add_executable(georeg_filter_eval filter_eval.cpp ${PROJECT_SOURCE_DIR}/bench/process_setup.cpp)
  target_compile_options(georeg_filter_eval PRIVATE ${GEOREG_WARNINGS})
  target_link_libraries(georeg_filter_eval PRIVATE georeg::filter georeg::io)
endif()
