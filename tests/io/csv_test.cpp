#include "georeg/io/csv.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <sstream>

#include "georeg/common/error.h"
#include "georeg/io/number_text.h"

namespace georeg::io {
namespace {

InputError csv_error(const std::string& text, void (*use)(CsvReader&) = nullptr) {
  std::istringstream in(text);
  try {
    CsvReader r(in, "x.csv");
    if (use) use(r);
    while (r.next()) {
    }
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return InputError("", "", "");
}

TEST(Csv, ReadsColumnsByName) {
  std::istringstream in(
      "# comment before the header\n"
      "t, lat ,lon,status\r\n"
      "\n"
      "1.5,50.1,8.6,0\n"
      "# a comment row\n"
      "  2.5 , \"51.0\" ,\"8,7\",-1\n");
  CsvReader r(in, "gnss.csv");
  EXPECT_EQ(r.header(), (std::vector<std::string>{"t", "lat", "lon", "status"}));
  const std::size_t t = r.column("t"), lat = r.column("lat"), lon = r.column("lon"), st = r.column("status");
  ASSERT_TRUE(r.next());
  EXPECT_EQ(r.line(), 4u);
  EXPECT_EQ(r.get_double(t), 1.5);
  EXPECT_EQ(r.get_finite(lat), 50.1);
  EXPECT_EQ(r.get_int(st, -1, 2), 0);
  ASSERT_TRUE(r.next());
  EXPECT_EQ(r.line(), 6u);
  EXPECT_EQ(r.get_double(lat), 51.0);
  EXPECT_EQ(r.field(lon), "8,7");
  EXPECT_EQ(r.get_int(st, -1, 2), -1);
  EXPECT_FALSE(r.next());
  EXPECT_FALSE(r.next());
  EXPECT_TRUE(r.has_column("lat"));
  EXPECT_FALSE(r.has_column("alt"));
}

TEST(Csv, ErrorsNameFileLineAndColumn) {
  InputError e = csv_error("t,gx\n0.1,0.2\n0.2,abc\n", [](CsvReader& r) {
    const std::size_t gx = r.column("gx");
    while (r.next()) r.get_double(gx);
  });
  EXPECT_EQ(std::string(e.what()), "x.csv:line 3, column 'gx': expected a number, got 'abc'");

  e = csv_error("t,gx\n0.1,nan\n", [](CsvReader& r) {
    while (r.next()) r.get_finite(1);
  });
  EXPECT_EQ(e.where(), "line 2, column 'gx'");
  EXPECT_NE(e.message().find("finite"), std::string::npos);

  e = csv_error("t,gx\n0.1\n");
  EXPECT_EQ(std::string(e.what()), "x.csv:line 2: expected 2 fields (as the header), got 1");
  e = csv_error("t,gx\n0.1,2,3\n");
  EXPECT_EQ(e.where(), "line 2");
  e = csv_error("t,gx\n0.1,\"2\n");
  EXPECT_NE(e.message().find("unterminated"), std::string::npos);
  e = csv_error("t,gx\n0.1,\"2\"x\n");
  EXPECT_NE(e.message().find("after a quoted field"), std::string::npos);
  e = csv_error("");
  EXPECT_NE(e.message().find("header"), std::string::npos);
  e = csv_error("# only a comment\n\n");
  EXPECT_NE(e.message().find("header"), std::string::npos);
  e = csv_error("t,t\n");
  EXPECT_NE(e.message().find("duplicate column 't'"), std::string::npos);
  e = csv_error("t,,x\n");
  EXPECT_NE(e.message().find("empty column name"), std::string::npos);
  e = csv_error("t,x\n", [](CsvReader& r) { r.column("stamp"); });
  EXPECT_EQ(std::string(e.what()), "x.csv:header: missing column 'stamp' (columns: t, x)");
  e = csv_error("t,s\n1,3\n", [](CsvReader& r) {
    while (r.next()) r.get_int(1, -1, 2);
  });
  EXPECT_EQ(std::string(e.what()), "x.csv:line 2, column 's': expected an integer in [-1, 2], got 3");
  e = csv_error("t,s\n1,1.0\n", [](CsvReader& r) {
    while (r.next()) r.get_int(1, -1, 2);
  });
  EXPECT_NE(e.message().find("expected an integer"), std::string::npos);
  e = csv_error("t,s\n1,99999999999999999999\n", [](CsvReader& r) {
    while (r.next()) r.get_int(1, -1, 2);
  });
  EXPECT_NE(e.message().find("expected an integer"), std::string::npos);
}

TEST(Csv, MissingFile) {
  try {
    CsvReader r("/nonexistent/imu.csv");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), "/nonexistent/imu.csv");
  }
}

TEST(Csv, WriteReadRoundTripIsBitExact) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1e7, 1e7);
  std::vector<std::array<double, 3>> rows;
  for (int i = 0; i < 200; ++i) rows.push_back({1.7e9 + i * 0.0123456789, u(rng), u(rng) * 1e-9});
  rows.push_back({0.1, -0.0, std::numeric_limits<double>::denorm_min()});
  std::stringstream ss;
  CsvWriter w(ss, {"t", "value", "tiny", "note"});
  for (std::size_t i = 0; i < rows.size(); ++i)
    w.add_time(rows[i][0]).add(rows[i][1]).add(rows[i][2]).add(i % 2 ? std::string_view("a, \"b\"") : " pad ").end_row();
  w.close();
  EXPECT_EQ(w.rows(), rows.size());
  CsvReader r(ss, "mem");
  std::size_t i = 0;
  while (r.next()) {
    ASSERT_LT(i, rows.size());
    EXPECT_EQ(r.get_double(0), rows[i][0]);
    EXPECT_EQ(r.get_double(1), rows[i][1]);
    EXPECT_EQ(r.get_double(2), rows[i][2]);
    EXPECT_EQ(r.field(3), i % 2 ? "a, \"b\"" : " pad ");
    ++i;
  }
  EXPECT_EQ(i, rows.size());
  EXPECT_TRUE(std::signbit(-0.0));
}

TEST(Csv, WriterChecksFieldCount) {
  std::stringstream ss;
  CsvWriter w(ss, {"a", "b"});
  w.add(1.0);
  EXPECT_THROW(w.end_row(), std::logic_error);
  EXPECT_THROW(w.add(std::string_view("x\ny")), std::invalid_argument);
}

TEST(NumberText, StrictParsingAndExactFormatting) {
  double d = 0;
  long long i = 0;
  EXPECT_TRUE(parse_double_text("+1.5e3", d));
  EXPECT_EQ(d, 1500.0);
  EXPECT_TRUE(parse_double_text("nan", d));
  EXPECT_TRUE(std::isnan(d));
  EXPECT_TRUE(parse_double_text("-inf", d));
  EXPECT_TRUE(std::isinf(d));
  for (const char* bad : {"", "+", "1.5x", " 1", "1 ", "infinity", "nan(1)", "0x10", "1,5", "--1"})
    EXPECT_FALSE(parse_double_text(bad, d)) << bad;
  EXPECT_TRUE(parse_int_text("-42", i));
  EXPECT_EQ(i, -42);
  for (const char* bad : {"", "1.0", "1e3", "99999999999999999999", "x"})
    EXPECT_FALSE(parse_int_text(bad, i)) << bad;
  EXPECT_EQ(format_time(12.5), "12.500000000");
  EXPECT_EQ(format_time(1700000000.123456789), "1700000000.123456717");  // exact double, %.9f
  const double fine = 0.1234567891234;  // needs more than 9 decimals
  ASSERT_TRUE(parse_double_text(format_time(fine), d));
  EXPECT_EQ(d, fine);
  EXPECT_EQ(format_time(fine).find('e'), std::string::npos);
  EXPECT_EQ(format_shortest(477269.50812345678), "477269.5081234568");
}

}  // namespace
}  // namespace georeg::io

namespace georeg::io {
namespace {
TEST(TextFuzzSeeds, CsvSeedsAreValid) {
  const std::string corpus = std::string(GEOREG_SOURCE_DIR) + "/fuzz/corpus/csv";
  for (const char* name : {"/gnss.csv", "/scans_crlf.csv"}) {
    CsvReader r(corpus + name);
    std::size_t rows = 0;
    while (r.next()) ++rows;
    EXPECT_GE(rows, 2u) << name;
  }
}
}  // namespace
}  // namespace georeg::io
