// Test helper: a scratch directory of its own for the running test.
//
// ctest runs every GoogleTest case as its own process, several at once
// (`ctest -j`), and two checkouts may run their suites on one machine, so a
// fixed name under /tmp lets one test delete another's files. The directory
// is named after the suite, the test and the process id; the first call in a
// test empties and creates it, later calls in the same test return it as is.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

namespace georeg::testing {

inline std::filesystem::path test_temp_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = "georeg_";
  name += info != nullptr ? std::string(info->test_suite_name()) + "." + info->name() : "no_test";
  name += "." + std::to_string(::getpid());
  for (char& c : name)
    if (c == '/') c = '_';  // parameterised test names contain '/'
  const auto dir = std::filesystem::temp_directory_path() / name;
  static std::string emptied;  // the directory this process already emptied
  if (emptied != dir.string()) {
    std::filesystem::remove_all(dir);
    emptied = dir.string();
  }
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace georeg::testing
