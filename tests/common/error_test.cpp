#include "georeg/common/error.h"

#include <gtest/gtest.h>

#include "georeg/common/log.h"

TEST(InputError, NamesSourceWhereAndWhat) {
  const georeg::InputError e("scans.csv", georeg::InputError::line(12), "expected 2 columns");
  EXPECT_STREQ(e.what(), "scans.csv:line 12: expected 2 columns");
  EXPECT_EQ(e.source(), "scans.csv");
}

TEST(LogLevel, UnknownLevelIsRejected) {
  EXPECT_NO_THROW(georeg::set_log_level("warn"));
  EXPECT_THROW(georeg::set_log_level("loud"), std::invalid_argument);
  georeg::set_log_level("info");
}
