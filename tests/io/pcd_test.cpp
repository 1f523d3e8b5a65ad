// PCD reader: the real VLP-16 scan of the shared data, the three DATA
// encodings, LZF streams made by hand, time-unit handling, and one test per
// class of bad input.
#include "common/expect_input_error.h"
#include "georeg/io/pcd.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "georeg/common/error.h"
#include "georeg/io/pointfile_lzf.h"

namespace georeg::io {
namespace {

const std::string kVlp16 = std::string(GEOREG_SHARED_DATA_DIR) + "/lidar/vlp16_1673400472138016708.pcd";

using georeg::testing::expect_input_error;

PcdFile parse_pcd(const std::string& bytes, const std::string& name = "mem.pcd") {
  std::istringstream in(bytes);
  return read_pcd(in, name);
}

std::string to_pcd(const PointTable& t, PcdEncoding e) {
  std::ostringstream out;
  write_pcd(out, t, e);
  return out.str();
}

TEST(Pcd, RealVelodyneScanFieldsTypesAndValues) {
  const PcdFile f = read_pcd(kVlp16);
  const auto& h = f.header;
  EXPECT_EQ(h.version, "0.7");
  EXPECT_EQ(h.encoding, PcdEncoding::kBinary);
  EXPECT_EQ(h.points, 14831u);
  EXPECT_EQ(h.width, 14831u);
  EXPECT_EQ(h.height, 1u);
  EXPECT_EQ(h.point_size(), 32u);
  const std::vector<std::pair<std::string, ScalarType>> expected = {
      {"x", ScalarType::kFloat32},         {"y", ScalarType::kFloat32},         {"z", ScalarType::kFloat32},
      {"intensity", ScalarType::kUInt8},   {"return_type", ScalarType::kUInt8}, {"channel", ScalarType::kUInt16},
      {"azimuth", ScalarType::kFloat32},   {"elevation", ScalarType::kFloat32}, {"distance", ScalarType::kFloat32},
      {"time_stamp", ScalarType::kUInt32}};
  ASSERT_EQ(f.table.num_columns(), expected.size());
  for (std::size_t k = 0; k < expected.size(); ++k) {
    EXPECT_EQ(f.table.columns()[k].name(), expected[k].first);
    EXPECT_EQ(f.table.columns()[k].type(), expected[k].second) << expected[k].first;
  }
  ASSERT_EQ(f.table.rows(), 14831u);
  const auto& x = f.table.at("x").values<float>();
  const auto& y = f.table.at("y").values<float>();
  const auto& z = f.table.at("z").values<float>();
  const auto& dist = f.table.at("distance").values<float>();
  const auto& ch = f.table.at("channel").values<std::uint16_t>();
  const auto& el = f.table.at("elevation").values<float>();
  const auto& az = f.table.at("azimuth").values<float>();
  double worst = 0;
  for (std::size_t i = 0; i < 14831; ++i) {
    const double r = std::sqrt(double(x[i]) * x[i] + double(y[i]) * y[i] + double(z[i]) * z[i]);
    worst = std::max(worst, std::abs(r - dist[i]));
    ASSERT_LE(ch[i], 15) << i;
    ASSERT_LE(std::abs(el[i]), 15.01 * M_PI / 180) << i;  // VLP-16: ±15°
    ASSERT_GE(az[i], 0.f);
    ASSERT_LT(az[i], 2 * M_PI);
    // z = distance · sin(elevation) + the laser's vertical calibration offset (≤ 2.5 cm).
    ASSERT_NEAR(std::sin(el[i]) * dist[i], z[i], 0.03) << i;
  }
  EXPECT_LT(worst, 1e-4);
  // First and last point, decoded independently (Python struct '<fffBBHfffI').
  EXPECT_FLOAT_EQ(x[0], 0.9658387303352356f);
  EXPECT_FLOAT_EQ(y[0], -0.005225741770118475f);
  EXPECT_EQ(f.table.at("intensity").get(0), 100);
  EXPECT_EQ(f.table.at("return_type").get(0), 6);
  EXPECT_EQ(ch[0], 8);
  EXPECT_EQ(f.table.at("time_stamp").get(0), 2384);
  EXPECT_EQ(ch[14830], 15);
  EXPECT_EQ(f.table.at("time_stamp").get(14830), 89856);
}

TEST(Pcd, RealScanAsCloudRingFromChannelTimeInNanoseconds) {
  CloudConversionStats st;
  const auto c = read_pcd_cloud(kVlp16, {}, &st);
  ASSERT_EQ(c.size(), 14831u);
  ASSERT_TRUE(c.has_ring() && c.has_time() && c.has_intensity());
  EXPECT_FALSE(c.has_label());
  EXPECT_EQ(st.ring_column, "channel");
  EXPECT_EQ(st.time_column, "time_stamp");
  EXPECT_EQ(st.time_offset_s, 0.0);  // offsets since scan start: kept
  EXPECT_EQ(c.ring[0], 8);
  EXPECT_FLOAT_EQ(c.time_s[0], 2384e-9f);
  EXPECT_FLOAT_EQ(c.time_s[14830], 89856e-9f);
  EXPECT_EQ(c.intensity[0], 100.f);
  const float t_max = *std::max_element(c.time_s.begin(), c.time_s.end());
  EXPECT_FLOAT_EQ(t_max, 1306368e-9f);
}

TEST(Pcd, RealScanThroughAsciiAndCompressedGivesTheSameTable) {
  const PcdFile bin = read_pcd(kVlp16);
  for (PcdEncoding e : {PcdEncoding::kAscii, PcdEncoding::kBinaryCompressed, PcdEncoding::kBinary}) {
    const std::string bytes = to_pcd(bin.table, e);
    if (e == PcdEncoding::kBinaryCompressed) {
      EXPECT_LT(bytes.size(), 474874u);  // LZF did compress
    }
    const PcdFile r = parse_pcd(bytes, "re.pcd");
    EXPECT_EQ(r.header.encoding, e);
    ASSERT_EQ(r.table.num_columns(), 10u);
    for (std::size_t k = 0; k < 10; ++k) {
      const Column& a = bin.table.columns()[k];
      const Column& b = r.table.columns()[k];
      ASSERT_EQ(a.type(), b.type());
      ASSERT_EQ(a.to_double(), b.to_double()) << a.name() << " encoding " << int(e);
    }
  }
}

PointTable every_type_table() {
  PointTable t;
  t.add(Column("i8", std::vector<std::int8_t>{-128, 0, 127}));
  t.add(Column("u8", std::vector<std::uint8_t>{0, 1, 255}));
  t.add(Column("i16", std::vector<std::int16_t>{-32768, 1, 32767}));
  t.add(Column("u16", std::vector<std::uint16_t>{0, 1, 65535}));
  t.add(Column("i32", std::vector<std::int32_t>{-2147483647 - 1, 1, 2147483647}));
  t.add(Column("u32", std::vector<std::uint32_t>{0, 1, 4294967295u}));
  t.add(Column("i64", std::vector<std::int64_t>{-(std::int64_t{1} << 62), 1, std::int64_t{1} << 62}));
  t.add(Column("u64", std::vector<std::uint64_t>{0, 1, std::uint64_t{1} << 63}));
  t.add(Column("f", std::vector<float>{-1.5f, std::numeric_limits<float>::quiet_NaN(), 3.4e38f}));
  t.add(Column("d", std::vector<double>{5655123.456789012, -0.0, 1e-300}));
  return t;
}

class PcdEncodings : public ::testing::TestWithParam<PcdEncoding> {};

TEST_P(PcdEncodings, EveryTypeRoundTripsExactly) {
  const PointTable t = every_type_table();
  const PcdFile r = parse_pcd(to_pcd(t, GetParam()));
  ASSERT_EQ(r.table.num_columns(), t.num_columns());
  ASSERT_EQ(r.table.rows(), 3u);
  for (std::size_t k = 0; k < t.num_columns(); ++k) {
    const Column& a = t.columns()[k];
    const Column& b = r.table.columns()[k];
    EXPECT_EQ(a.name(), b.name());
    EXPECT_EQ(a.type(), b.type()) << a.name();
    for (std::size_t i = 0; i < 3; ++i) {
      if (std::isnan(a.get(i))) {
        EXPECT_TRUE(std::isnan(b.get(i)));
      } else {
        EXPECT_EQ(a.get(i), b.get(i)) << a.name() << " row " << i;
      }
    }
  }
  EXPECT_EQ(r.table.at("u64").values<std::uint64_t>()[2], std::uint64_t{1} << 63);
  EXPECT_EQ(r.table.at("i64").values<std::int64_t>()[0], -(std::int64_t{1} << 62));
}

INSTANTIATE_TEST_SUITE_P(All, PcdEncodings,
                         ::testing::Values(PcdEncoding::kAscii, PcdEncoding::kBinary, PcdEncoding::kBinaryCompressed));

TEST(Pcd, HandWrittenAsciiWithCountPaddingAndComments) {
  const std::string text =
      "# .PCD v.7 - Point Cloud Data file format\n"
      "VERSION .7\nFIELDS x y z normal _ label\nSIZE 4 4 4 4 1 4\nTYPE F F F F U U\nCOUNT 1 1 1 3 2 1\n"
      "WIDTH 2\nHEIGHT 2\nVIEWPOINT 1 2 3 1 0 0 0\nPOINTS 4\nDATA ascii\n"
      "0.5 1 2 0 0 1 7 7 3\n"
      "nan nan nan 0 0 0 0 0 0\n"
      "\n"
      "-1e2 2.25 3 1 0 0 0 0 4294967295\n"
      "4 5 6 0 1 0 0 0 2\n";
  const PcdFile f = parse_pcd(text, "hand.pcd");
  EXPECT_EQ(f.header.width, 2u);
  EXPECT_EQ(f.header.height, 2u);
  EXPECT_EQ(f.header.viewpoint[2], 3.0);
  std::vector<std::string> names;
  for (const auto& c : f.table.columns()) names.push_back(c.name());
  EXPECT_EQ(names, (std::vector<std::string>{"x", "y", "z", "normal_0", "normal_1", "normal_2", "label"}));
  EXPECT_EQ(f.table.at("x").get(2), -100.0);
  EXPECT_EQ(f.table.at("normal_2").get(0), 1.0);
  EXPECT_EQ(f.table.at("label").get(2), 4294967295.0);
  EXPECT_TRUE(std::isnan(f.table.at("y").get(1)));
  // As a cloud: the NaN point is dropped; labels are outside 0..6, so not read.
  CloudFieldConfig cfg;
  cfg.read_labels = false;
  CloudConversionStats st;
  const auto c = pcd_to_cloud(f, "hand.pcd", cfg, &st);
  EXPECT_EQ(c.size(), 3u);
  EXPECT_EQ(st.dropped_non_finite, 1u);
  EXPECT_EQ(c.xyz[1], Eigen::Vector3f(-100.f, 2.25f, 3.f));
  expect_input_error([&] { pcd_to_cloud(f, "hand.pcd"); }, "hand.pcd", "field 'label'", "point 2: label 4294967295");
}

TEST(Pcd, TimeUnitsAndAbsoluteTimes) {
  PointTable t;
  t.add(Column("x", std::vector<float>{0, 1, 2}));
  t.add(Column("y", std::vector<float>{0, 0, 0}));
  t.add(Column("z", std::vector<float>{0, 0, 0}));
  // Absolute clock readings in seconds (double): the minimum is subtracted in double.
  t.add(Column("timestamp", std::vector<double>{1673400472.125, 1673400472.1, 1673400472.2}));
  CloudConversionStats st;
  auto c = table_to_cloud(t, "abs.pcd", {}, &st);
  EXPECT_EQ(st.time_offset_s, 1673400472.1);
  EXPECT_NEAR(c.time_s[0], 0.025, 1e-6);
  EXPECT_NEAR(c.time_s[2], 0.1, 1e-6);
  CloudFieldConfig keep;
  keep.time_origin = "keep";
  EXPECT_FLOAT_EQ(table_to_cloud(t, "abs.pcd", keep).time_s[1], 1673400472.1f);

  PointTable u;
  u.add(Column("x", std::vector<float>{0, 1}));
  u.add(Column("y", std::vector<float>{0, 0}));
  u.add(Column("z", std::vector<float>{0, 0}));
  u.add(Column("t", std::vector<std::uint32_t>{0, 50000}));
  EXPECT_FLOAT_EQ(table_to_cloud(u, "u.pcd").time_s[1], 50e-6f);  // integer: ns
  CloudFieldConfig us;
  us.time_unit = "us";
  EXPECT_FLOAT_EQ(table_to_cloud(u, "u.pcd", us).time_s[1], 0.05f);
  CloudFieldConfig bad;
  bad.time_unit = "minutes";
  expect_input_error([&] { table_to_cloud(u, "u.pcd", bad); }, "u.pcd", "field 'time_unit'", "unknown time unit");
}

// ---------------------------------------------------------------- LZF
TEST(Lzf, HandMadeStreamWithOverlappingAndExtendedReferences) {
  // literal "abc"; back reference len 3+2 = 5 at distance 3 ("abcab");
  // extended reference len 7+10+2 = 19 at distance 1 (run of 'b').
  const std::vector<unsigned char> in = {0x02, 'a', 'b', 'c', 0x60, 0x02, 0xE0, 10, 0x00};
  const auto out = detail::lzf_decompress(in.data(), in.size(), 8 + 19);
  EXPECT_EQ(std::string(out.begin(), out.end()), "abcabcab" + std::string(19, 'b'));
}

TEST(Lzf, RejectsMalformedStreams) {
  const std::vector<unsigned char> before_start = {0x00, 'a', 0x20, 0x05};  // distance 6 > 1 byte of output
  EXPECT_THROW(detail::lzf_decompress(before_start.data(), before_start.size(), 4), detail::LzfError);
  const std::vector<unsigned char> short_literal = {0x05, 'a', 'b'};
  try {
    detail::lzf_decompress(short_literal.data(), short_literal.size(), 6);
    FAIL();
  } catch (const detail::LzfError& e) {
    EXPECT_EQ(e.offset, 0u);
  }
  const std::vector<unsigned char> ok = {0x01, 'a', 'b'};
  EXPECT_THROW(detail::lzf_decompress(ok.data(), ok.size(), 3), detail::LzfError);  // too short
  EXPECT_THROW(detail::lzf_decompress(ok.data(), ok.size(), 1), detail::LzfError);  // too long
  const std::vector<unsigned char> cut = {0x00, 'a', 0xE0};
  EXPECT_THROW(detail::lzf_decompress(cut.data(), cut.size(), 20), detail::LzfError);
}

TEST(Lzf, CompressorRoundTripsAndCompresses) {
  std::mt19937 rng(5);
  for (int kind = 0; kind < 3; ++kind) {
    std::vector<unsigned char> data(100000);
    for (std::size_t i = 0; i < data.size(); ++i) {
      data[i] = kind == 0 ? static_cast<unsigned char>(rng()) : kind == 1 ? 7 : static_cast<unsigned char>(i % 251 / 3);
    }
    const auto c = detail::lzf_compress(data.data(), data.size());
    EXPECT_EQ(detail::lzf_decompress(c.data(), c.size(), data.size()), data) << kind;
    if (kind > 0) {
      EXPECT_LT(c.size(), data.size() / 20) << kind;
      EXPECT_LE(data.size(), c.size() * detail::kLzfMaxExpansion);
    }
  }
  EXPECT_TRUE(detail::lzf_compress(nullptr, 0).empty());
}

// ---------------------------------------------------------------- bad input
const std::string kPcdHead = "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT 1\n"
                          "POINTS 2\n";

TEST(PcdErrors, HeaderProblemsNameTheLine) {
  expect_input_error([] { parse_pcd("", "e.pcd"); }, "e.pcd", "line 1", "empty file");
  expect_input_error([] { parse_pcd("VERSION 0.7\nFIELDZ x\n", "k.pcd"); }, "k.pcd", "line 2", "unknown header keyword");
  expect_input_error([] { parse_pcd("VERSION 0.7\nFIELDS x y\nSIZE 4\nTYPE F F\nWIDTH 1\nDATA ascii\n", "s.pcd"); },
                     "s.pcd", "line 6", "SIZE has 1 entries, FIELDS 2");
  expect_input_error([] { parse_pcd("FIELDS x\nSIZE 3\nTYPE F\nWIDTH 1\nDATA ascii\n0\n", "t.pcd"); }, "t.pcd", "line 5",
                     "TYPE F with SIZE 3 is not supported");
  expect_input_error([] { parse_pcd("FIELDS x\nSIZE 4\nTYPE Q\nWIDTH 1\nDATA ascii\n0\n", "t.pcd"); }, "t.pcd", "line 5",
                     "TYPE Q");
  expect_input_error([] { parse_pcd("FIELDS x\nSIZE 4\nTYPE F\nCOUNT 0\nWIDTH 1\nDATA ascii\n0\n", "c.pcd"); }, "c.pcd",
                     "line 6", "COUNT of field 'x'");
  expect_input_error([] { parse_pcd("FIELDS x\nSIZE 4\nTYPE F\nWIDTH 2\nHEIGHT 2\nPOINTS 3\nDATA ascii\n", "p.pcd"); },
                     "p.pcd", "line 7", "POINTS 3 disagrees with WIDTH × HEIGHT");
  expect_input_error([] { parse_pcd("FIELDS x\nSIZE 4\nTYPE F\nWIDTH 1\n", "d.pcd"); }, "d.pcd", "line 4",
                     "expected a 'DATA' line");
  expect_input_error([] { parse_pcd("FIELDS x\nSIZE 4\nTYPE F\nWIDTH 1\nDATA zip\n", "d.pcd"); }, "d.pcd", "line 5",
                     "unknown DATA 'zip'");
  expect_input_error([] { parse_pcd("FIELDS x\nSIZE 4\nTYPE F\nWIDTH -1\nDATA ascii\n", "w.pcd"); }, "w.pcd", "line 4",
                     "WIDTH <non-negative integer>");
  expect_input_error([] { parse_pcd("FIELDS x x\nSIZE 4 4\nTYPE F F\nWIDTH 0\nDATA binary\n", "dup.pcd"); }, "dup.pcd",
                     "field 'x'", "named twice");
  expect_input_error([] { parse_pcd("FIELDS a b\nSIZE 4 4\nTYPE F F\nCOUNT 65536 1\nWIDTH 0\nDATA binary\n", "v.pcd"); },
                     "v.pcd", "line 6", "65537 values per point");
  expect_input_error([] { parse_pcd(std::string(200000, 'A'), "bin.pcd"); }, "bin.pcd", "byte 0", "not a text header");
}

TEST(PcdErrors, BinarySizeDisagreesWithHeader) {
  const std::string h = kPcdHead + "DATA binary\n";
  const std::string at = "byte " + std::to_string(h.size());
  expect_input_error([&] { parse_pcd(h + std::string(12, '\0'), "tr.pcd"); }, "tr.pcd", at,
                     "2 points need 24 bytes of binary data, only 12 are left");
  expect_input_error([&] { parse_pcd(h + std::string(30, '\0'), "lg.pcd"); }, "lg.pcd",
                     "byte " + std::to_string(h.size() + 24), "6 bytes after the last point");
  std::string huge = h;
  huge.replace(huge.find("WIDTH 2"), 7, "WIDTH 4611686018427387904");
  huge.replace(huge.find("POINTS 2"), 8, "POINTS 4611686018427387904");
  expect_input_error([&] { parse_pcd(huge + std::string(24, '\0'), "of.pcd"); }, "of.pcd", "byte", "overflows");
}

TEST(PcdErrors, CompressedSizesAndCorruptLzf) {
  PointTable t;
  t.add(Column("x", std::vector<float>(100, 1.f)));
  const std::string good = to_pcd(t, PcdEncoding::kBinaryCompressed);
  const std::size_t body = good.find("binary_compressed\n") + 18;
  ASSERT_NO_THROW(parse_pcd(good));
  auto patch_u32 = [&](std::size_t at, std::uint32_t v) {
    std::string s = good;
    std::memcpy(s.data() + at, &v, 4);
    return s;
  };
  expect_input_error([&] { parse_pcd(patch_u32(body + 4, 404), "u.pcd"); }, "u.pcd", "byte " + std::to_string(body + 4),
                     "uncompressed size 404 disagrees");
  expect_input_error([&] { parse_pcd(patch_u32(body, 1u << 30), "c.pcd"); }, "c.pcd", "byte " + std::to_string(body),
                     "exceeds the");
  expect_input_error([&] { parse_pcd(good.substr(0, good.size() - 1), "cut.pcd"); }, "cut.pcd", "byte", "exceeds the");
  expect_input_error([&] { parse_pcd(good + "x", "tail.pcd"); }, "tail.pcd", "byte", "1 bytes after the compressed data");
  // A back reference to before the start, right at the first LZF byte.
  std::string bad = good;
  bad[body + 8] = static_cast<char>(0x3F);
  bad[body + 9] = static_cast<char>(0xFF);
  expect_input_error([&] { parse_pcd(bad, "lzf.pcd"); }, "lzf.pcd", "byte " + std::to_string(body + 8), "corrupt LZF");
  // A bomb: 8 compressed bytes cannot expand to 400 MB.
  PointTable big;
  big.add(Column("x", std::vector<float>(1, 0.f)));
  std::string bomb = to_pcd(big, PcdEncoding::kBinaryCompressed);
  bomb.replace(bomb.find("WIDTH 1"), 7, "WIDTH 100000000");
  bomb.replace(bomb.find("POINTS 1"), 8, "POINTS 100000000");
  const std::size_t b2 = bomb.find("binary_compressed\n") + 18;
  const std::uint32_t usize = 400000000;
  std::memcpy(bomb.data() + b2 + 4, &usize, 4);
  expect_input_error([&] { parse_pcd(bomb, "bomb.pcd"); }, "bomb.pcd", "byte", "impossible");
}

TEST(PcdErrors, AsciiRowsNameTheLine) {
  const std::string h = kPcdHead + "DATA ascii\n";  // data starts on line 10
  expect_input_error([&] { parse_pcd(h + "1 2 3\n4 5\n", "a.pcd"); }, "a.pcd", "line 11", "point 1 has 2 values, expected 3");
  expect_input_error([&] { parse_pcd(h + "1 2 3\n4 5 x\n", "a.pcd"); }, "a.pcd", "line 11", "'x' is not a valid F4");
  // Too few bytes for 2 points at all: caught before parsing, at the first data byte.
  expect_input_error([&] { parse_pcd(h + "1 2 3\n", "a.pcd"); }, "a.pcd", "byte " + std::to_string(h.size()),
                     "file truncated or POINTS wrong");
  expect_input_error([&] { parse_pcd(h + "1 2 3\n\n\n\n\n\n", "a.pcd"); }, "a.pcd", "line 16", "after 1 of 2 points");
  expect_input_error([&] { parse_pcd(h + "1 2 3\n4 5 6\n7 8 9\n", "a.pcd"); }, "a.pcd", "line 12", "POINTS is too small");
  const std::string u = "FIELDS l\nSIZE 1\nTYPE U\nWIDTH 1\nDATA ascii\n";
  expect_input_error([&] { parse_pcd(u + "256\n", "u.pcd"); }, "u.pcd", "line 6", "'256' is not a valid U1");
  expect_input_error([&] { parse_pcd(u + "-1\n", "u.pcd"); }, "u.pcd", "line 6", "not a valid U1");
}

}  // namespace
}  // namespace georeg::io

namespace georeg::io {
namespace {
// The fuzzing seeds (fuzz/make_corpus.py, assembled from the format
// descriptions, not by georeg) must all be valid files.
TEST(PcdCorpus, FuzzSeedsAreValidFiles) {
  const std::filesystem::path dir = std::filesystem::path(GEOREG_SOURCE_DIR) / "fuzz" / "corpus" / "pcd";
  std::size_t n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    SCOPED_TRACE(e.path().string());
    EXPECT_NO_THROW(read_pcd(e.path().string()));
    ++n;
  }
  EXPECT_GE(n, 3u);
}
}  // namespace
}  // namespace georeg::io
