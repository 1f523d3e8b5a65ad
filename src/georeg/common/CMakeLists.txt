configure_file(version.h.in ${PROJECT_BINARY_DIR}/generated/georeg/common/version.h @ONLY)
georeg_module(common
  SOURCES log.cpp huge_pages.cpp
  PUBLIC_DEPS spdlog::spdlog)
target_include_directories(georeg_common PUBLIC ${PROJECT_BINARY_DIR}/generated)
