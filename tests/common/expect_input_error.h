// Test helper: runs f and expects a georeg::InputError whose source is
// `source`, whose location contains `where` and whose message contains `what`.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "georeg/common/error.h"

namespace georeg::testing {

template <class F>
void expect_input_error(F f, const std::string& source, const std::string& where, const std::string& what) {
  try {
    f();
    FAIL() << "no InputError thrown (expected " << where << ": " << what << ")";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), source) << e.what();
    EXPECT_NE(e.where().find(where), std::string::npos) << e.what();
    EXPECT_NE(e.message().find(what), std::string::npos) << e.what();
  }
}

}  // namespace georeg::testing
