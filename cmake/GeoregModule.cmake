# Helpers shared by every module, test and benchmark folder.

# Warnings are errors on the project's own code only.
option(GEOREG_WERROR "Treat warnings in georeg's own code as errors" ON)
set(GEOREG_WARNINGS -Wall -Wextra -Wno-deprecated-declarations)
if(GEOREG_WERROR)
  list(APPEND GEOREG_WARNINGS -Werror)
endif()

# georeg_module(NAME SOURCES ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
# Creates the static library georeg_<NAME> (alias georeg::<NAME>).
function(georeg_module NAME)
  cmake_parse_arguments(M "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  if(NOT M_SOURCES)
    message(STATUS "georeg: module ${NAME} has no sources yet; skipped")
    return()
  endif()
  add_library(georeg_${NAME} STATIC ${M_SOURCES})
  add_library(georeg::${NAME} ALIAS georeg_${NAME})
  target_include_directories(georeg_${NAME} PUBLIC ${PROJECT_SOURCE_DIR}/src)
  target_compile_options(georeg_${NAME} PRIVATE ${GEOREG_WARNINGS})
  target_link_libraries(georeg_${NAME} PUBLIC Eigen3::Eigen ${M_PUBLIC_DEPS} PRIVATE ${M_PRIVATE_DEPS})
  set_target_properties(georeg_${NAME} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()

# georeg_test(NAME SOURCES ... DEPS ... [FLIGHT]): one GoogleTest executable
# test_<NAME>, ctest labels "unit;<NAME>". With FLIGHT: a test that simulates a
# whole (small, `ci` scenario) flight, labels "flight;<NAME>" — the release
# preset runs it; the sanitizer build, where it would take minutes, does not
# build it (GEOREG_BUILD_FLIGHT_TESTS=OFF there).
function(georeg_test NAME)
  cmake_parse_arguments(T "FLIGHT" "" "SOURCES;DEPS" ${ARGN})
  set(kind "test suite")
  set(label unit)
  if(T_FLIGHT)
    if(NOT GEOREG_BUILD_FLIGHT_TESTS)
      return()
    endif()
    set(kind "flight test")
    set(label flight)
  endif()
  if(NOT T_SOURCES)
    message(STATUS "georeg: ${kind} ${NAME} has no sources yet; skipped")
    return()
  endif()
  foreach(dep ${T_DEPS})
    string(REPLACE "georeg::" "georeg_" dep_target ${dep})
    if(NOT TARGET ${dep_target})
      message(STATUS "georeg: ${kind} ${NAME} needs ${dep}, not built yet; skipped")
      return()
    endif()
  endforeach()
  add_executable(test_${NAME} ${T_SOURCES})
  target_compile_options(test_${NAME} PRIVATE ${GEOREG_WARNINGS})
  target_include_directories(test_${NAME} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(test_${NAME} PRIVATE
      GEOREG_SHARED_DATA_DIR="${GEOREG_SHARED_DATA_DIR}"
      GEOREG_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      GEOREG_BINARY_DIR="${PROJECT_BINARY_DIR}")
  target_link_libraries(test_${NAME} PRIVATE ${T_DEPS} GTest::gtest GTest::gtest_main)
  # Flight tests share one simulated `ci` flight in the build tree (simulated by
  # whichever runs first): they hold a lock so ctest -j never runs two at once.
  set(lock)
  if(T_FLIGHT)
    set(lock RESOURCE_LOCK sim_ci)
  endif()
  gtest_discover_tests(test_${NAME} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS "${label};${NAME}" ${lock})
endfunction()

# georeg_bench(NAME SOURCES ... DEPS ...): one Google Benchmark executable bench_<NAME>.
function(georeg_bench NAME)
  cmake_parse_arguments(B "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(bench_${NAME} ${B_SOURCES} ${PROJECT_SOURCE_DIR}/bench/process_setup.cpp)
  target_compile_options(bench_${NAME} PRIVATE ${GEOREG_WARNINGS})
  target_compile_definitions(bench_${NAME} PRIVATE GEOREG_SHARED_DATA_DIR="${GEOREG_SHARED_DATA_DIR}")
  target_link_libraries(bench_${NAME} PRIVATE ${B_DEPS} georeg::common benchmark::benchmark)
endfunction()

# georeg_fuzz(NAME SOURCES ... DEPS ...): one libFuzzer executable fuzz_<NAME> (clang only).
function(georeg_fuzz NAME)
  cmake_parse_arguments(F "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(fuzz_${NAME} ${F_SOURCES})
  target_compile_options(fuzz_${NAME} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(fuzz_${NAME} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(fuzz_${NAME} PRIVATE ${F_DEPS})
endfunction()

