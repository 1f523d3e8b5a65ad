cmake_minimum_required(VERSION 3.25)
project(georeg VERSION 0.1.0 LANGUAGES CXX)

# georeg: LiDAR registration against georeferenced models ([P] SSRR 2024).
# One static library per module (georeg_<module>) so that the dependency
# direction of docs/architecture.md is enforced by the linker.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

option(GEOREG_BUILD_TESTS "Build the GoogleTest suites" ON)
option(GEOREG_BUILD_BENCH "Build the Google Benchmark targets" ON)
option(GEOREG_BUILD_APPS "Build the georeg command-line tool" ON)
option(GEOREG_BUILD_FLIGHT_TESTS "Build the tests that simulate a whole flight (ctest label 'flight')" ON)
option(GEOREG_BUILD_FUZZ "Build libFuzzer targets (needs clang)" OFF)
option(GEOREG_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
set(GEOREG_SHARED_DATA_DIR "${CMAKE_SOURCE_DIR}/../shared/data" CACHE PATH
    "Folder with the real public test files (../shared/data beside the clone)")

list(APPEND CMAKE_MODULE_PATH "${CMAKE_SOURCE_DIR}/cmake")
include(GeoregModule)

if(GEOREG_BUILD_FUZZ)
  # Instrument every library the fuzz targets link, not only the harnesses,
  # so coverage and ASan/UBSan see the readers themselves.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(GEOREG_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  # GCC 12 reports false "may be used uninitialized" inside libstdc++ (std::regex, std::function)
  # when the sanitizers change inlining; keep it a warning in this build only.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options(-Wno-error=maybe-uninitialized)
  endif()
endif()

# GCC 12 reports a false -Wrestrict inside libstdc++'s std::string operator+ at -O3 when a unity
# batch inlines a test's string concatenations (GCC PR 105651, fixed in GCC 13): disabled there (ASan checks real overlaps).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  add_compile_options(-Wno-restrict)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
find_package(TBB REQUIRED)
find_package(Ceres REQUIRED)
find_package(PROJ REQUIRED CONFIG)
find_package(GDAL REQUIRED CONFIG)
find_package(citygml REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CGAL REQUIRED)
find_package(embree 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(PNG REQUIRED)

add_subdirectory(src/georeg)
if(GEOREG_BUILD_APPS)
  add_subdirectory(apps/georeg)
endif()

if(GEOREG_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
if(GEOREG_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
if(GEOREG_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
