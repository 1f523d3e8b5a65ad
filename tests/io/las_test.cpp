// LAS reader/writer: files assembled byte by byte from the LAS 1.4 R15 tables
// (independent of our writer), round trips of every version/format pair,
// header fields the writer must set, streaming, and one test per bad input.
#include "common/temp_dir.h"
#include "common/expect_input_error.h"
#include "georeg/io/las.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <random>
#include <sstream>

#include "georeg/common/error.h"

namespace georeg::io {
namespace {

using georeg::testing::expect_input_error;

/// Little-endian byte string builder with patching at absolute offsets.
struct Bytes {
  std::string s;
  template <class T>
  void put(T v) {
    s.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  template <class T>
  void set(std::size_t at, T v) {
    std::memcpy(s.data() + at, &v, sizeof(T));
  }
  void fixed(const std::string& t, std::size_t n) {
    std::string x = t;
    x.resize(n, '\0');
    s += x;
  }
};

/// A LAS header written field by field after the specification tables.
Bytes spec_header(int minor, int format, std::uint16_t record_length, std::uint64_t count, std::uint32_t num_vlrs,
                  std::uint32_t vlr_bytes) {
  const std::uint16_t hs = minor == 4 ? 375 : minor == 3 ? 235 : 227;
  Bytes b;
  b.s = "LASF";
  b.put<std::uint16_t>(7);             // file source id
  b.put<std::uint16_t>(minor == 4 ? 0x11 : 0x01);  // global encoding
  b.fixed("", 16);                     // GUID
  b.put<std::uint8_t>(1);
  b.put<std::uint8_t>(static_cast<std::uint8_t>(minor));
  b.fixed("hand made", 32);
  b.fixed("spec tables", 32);
  b.put<std::uint16_t>(40);
  b.put<std::uint16_t>(2024);
  b.put<std::uint16_t>(hs);
  b.put<std::uint32_t>(hs + vlr_bytes);  // offset to point data
  b.put<std::uint32_t>(num_vlrs);
  b.put<std::uint8_t>(static_cast<std::uint8_t>(format));
  b.put<std::uint16_t>(record_length);
  b.put<std::uint32_t>(format >= 6 ? 0 : static_cast<std::uint32_t>(count));  // legacy count
  for (int k = 0; k < 5; ++k) b.put<std::uint32_t>(format >= 6 ? 0 : (k == 0 ? static_cast<std::uint32_t>(count) : 0));
  for (double s : {0.01, 0.01, 0.001}) b.put(s);
  for (double o : {356000.0, 5655000.0, 0.0}) b.put(o);
  for (double v : {356100.0, 356000.0, 5655100.0, 5655000.0, 100.0, 0.0}) b.put(v);  // max/min x, y, z
  if (minor >= 3) b.put<std::uint64_t>(0);  // waveform
  if (minor >= 4) {
    b.put<std::uint64_t>(0);  // EVLR start
    b.put<std::uint32_t>(0);  // number of EVLRs
    b.put<std::uint64_t>(count);
    b.put<std::uint64_t>(count);
    for (int k = 1; k < 15; ++k) b.put<std::uint64_t>(0);
  }
  EXPECT_EQ(b.s.size(), hs);
  return b;
}

LasFile parse_las(const std::string& bytes, const std::string& name = "mem.las") {
  std::istringstream in(bytes);
  return read_las(in, name);
}

TEST(Las, HandMadeLas12Format1) {
  Bytes b = spec_header(2, 1, 28, 2, 0, 0);
  // Point 0: X Y Z, intensity, returns (2 of 3, scan dir, edge), class 6 + synthetic, angle -12, user 9, source 77, gps.
  b.put<std::int32_t>(1234);
  b.put<std::int32_t>(-5);
  b.put<std::int32_t>(45678);
  b.put<std::uint16_t>(900);
  b.put<std::uint8_t>(2 | (3 << 3) | (1 << 6) | (1 << 7));
  b.put<std::uint8_t>(6 | (1 << 5));
  b.put<std::int8_t>(-12);
  b.put<std::uint8_t>(9);
  b.put<std::uint16_t>(77);
  b.put<double>(123456.789);
  // Point 1: zeros but class 31 (all 5 bits), withheld.
  b.put<std::int32_t>(0);
  b.put<std::int32_t>(0);
  b.put<std::int32_t>(0);
  b.put<std::uint16_t>(0);
  b.put<std::uint8_t>(1 | (1 << 3));
  b.put<std::uint8_t>(31 | (1 << 7));
  b.put<std::int8_t>(0);
  b.put<std::uint8_t>(0);
  b.put<std::uint16_t>(0);
  b.put<double>(0.5);
  const LasFile f = parse_las(b.s);
  EXPECT_EQ(f.header.version_minor, 2);
  EXPECT_EQ(f.header.point_format, 1);
  EXPECT_EQ(f.header.point_count, 2u);
  EXPECT_EQ(f.header.system_identifier, "hand made");
  EXPECT_EQ(f.header.creation_year, 2024);
  EXPECT_TRUE(f.header.has_gps_time());
  EXPECT_FALSE(f.header.has_rgb());
  const LasPoints& p = f.points;
  ASSERT_EQ(p.size(), 2u);
  EXPECT_DOUBLE_EQ(p.xyz[0].x(), 356000.0 + 12.34);
  EXPECT_DOUBLE_EQ(p.xyz[0].y(), 5655000.0 - 0.05);
  EXPECT_DOUBLE_EQ(p.xyz[0].z(), 45.678);
  EXPECT_EQ(p.intensity[0], 900);
  EXPECT_EQ(p.return_number[0], 2);
  EXPECT_EQ(p.number_of_returns[0], 3);
  EXPECT_EQ(p.classification[0], 6);
  EXPECT_EQ(p.flags[0], 0x01 | 0x10 | 0x20);  // synthetic, scan direction, edge
  EXPECT_EQ(p.scan_angle_deg[0], -12.f);
  EXPECT_EQ(p.user_data[0], 9);
  EXPECT_EQ(p.point_source_id[0], 77);
  EXPECT_EQ(p.gps_time[0], 123456.789);
  EXPECT_EQ(p.classification[1], 31);
  EXPECT_EQ(p.flags[1], 0x04);  // withheld
  EXPECT_TRUE(p.rgb.empty());
}

TEST(Las, HandMadeLas14Format7WithWktVlr) {
  const std::string wkt = "PROJCS[\"ETRS89 / UTM zone 32N\",AUTHORITY[\"EPSG\",\"25832\"]]";
  Bytes vlr;
  vlr.put<std::uint16_t>(0);
  vlr.fixed("LASF_Projection", 16);
  vlr.put<std::uint16_t>(2112);
  vlr.put<std::uint16_t>(static_cast<std::uint16_t>(wkt.size() + 1));
  vlr.fixed("OGC WKT", 32);
  vlr.s += wkt;
  vlr.s += '\0';
  Bytes b = spec_header(4, 7, 36 + 4, 1, 1, static_cast<std::uint32_t>(vlr.s.size()));  // 4 extra bytes per point
  b.s += vlr.s;
  b.put<std::int32_t>(-100);
  b.put<std::int32_t>(250);
  b.put<std::int32_t>(99999);
  b.put<std::uint16_t>(65535);
  b.put<std::uint8_t>(7 | (9 << 4));                    // return 7 of 9
  b.put<std::uint8_t>(0x08 | (2 << 4) | (1 << 7));      // overlap, scanner channel 2, edge
  b.put<std::uint8_t>(200);                             // 8-bit class
  b.put<std::uint8_t>(3);
  b.put<std::int16_t>(-5000);                           // −30°
  b.put<std::uint16_t>(4);
  b.put<double>(-1.25e8);
  b.put<std::uint16_t>(1);
  b.put<std::uint16_t>(2);
  b.put<std::uint16_t>(65535);
  b.put<std::uint32_t>(0xDEADBEEF);                     // extra bytes
  const LasFile f = parse_las(b.s, "v14.las");
  EXPECT_EQ(f.header.wkt, wkt);
  EXPECT_EQ(f.header.global_encoding & 0x10, 0x10);
  ASSERT_EQ(f.header.vlrs.size(), 1u);
  EXPECT_EQ(f.header.vlrs[0].description, "OGC WKT");
  const LasPoints& p = f.points;
  ASSERT_EQ(p.size(), 1u);
  EXPECT_DOUBLE_EQ(p.xyz[0].x(), 355999.0);
  EXPECT_DOUBLE_EQ(p.xyz[0].y(), 5655002.5);
  EXPECT_DOUBLE_EQ(p.xyz[0].z(), 99.999);
  EXPECT_EQ(p.intensity[0], 65535);
  EXPECT_EQ(p.return_number[0], 7);
  EXPECT_EQ(p.number_of_returns[0], 9);
  EXPECT_EQ(p.classification[0], 200);
  EXPECT_EQ(p.flags[0], 0x08 | 0x20 | (2 << 6));
  EXPECT_FLOAT_EQ(p.scan_angle_deg[0], -30.f);
  EXPECT_EQ(p.gps_time[0], -1.25e8);
  EXPECT_EQ(p.rgb[0], (std::array<std::uint16_t, 3>{1, 2, 65535}));
}

LasPoints random_points(std::size_t n, unsigned seed, bool gps, bool rgb, bool nir, bool legacy) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> mm(0, 1000000);
  LasPoints p;
  for (std::size_t i = 0; i < n; ++i) {
    p.xyz.emplace_back(356000.0 + mm(rng) * 1e-3, 5655000.0 + mm(rng) * 1e-3, 40.0 + mm(rng) * 1e-4);
    p.intensity.push_back(static_cast<std::uint16_t>(rng()));
    const int nr = 1 + static_cast<int>(rng() % (legacy ? 5 : 15));
    p.number_of_returns.push_back(static_cast<std::uint8_t>(nr));
    p.return_number.push_back(static_cast<std::uint8_t>(1 + rng() % nr));
    p.classification.push_back(static_cast<std::uint8_t>(rng() % (legacy ? 32 : 256)));
    p.flags.push_back(static_cast<std::uint8_t>(rng() % (legacy ? 0x40 : 0x100)) & (legacy ? 0x37 : 0xFF));
    p.scan_angle_deg.push_back(legacy ? float(int(rng() % 181) - 90) : float(int(rng() % 60001) - 30000) * 0.006f);
    p.user_data.push_back(static_cast<std::uint8_t>(rng()));
    p.point_source_id.push_back(static_cast<std::uint16_t>(rng()));
    if (gps) p.gps_time.push_back(1.0e8 + i * 1e-5);
    if (rgb) p.rgb.push_back({std::uint16_t(rng()), std::uint16_t(rng()), std::uint16_t(rng())});
    if (nir) p.nir.push_back(static_cast<std::uint16_t>(rng()));
  }
  return p;
}

struct VersionFormat {
  int minor, format;
};

class LasRoundTrip : public ::testing::TestWithParam<VersionFormat> {};

TEST_P(LasRoundTrip, EveryAttributeSurvives) {
  const auto [minor, format] = GetParam();
  const bool gps = format == 1 || format == 3 || format >= 6;
  const bool rgb = format == 2 || format == 3 || format == 7 || format == 8;
  const LasPoints p = random_points(500, 100 + format, gps, rgb, format == 8, format < 6);
  LasWriteOptions o;
  o.version_minor = minor;
  o.point_format = format;
  std::stringstream ss;
  write_las(ss, p, o);
  const LasFile f = parse_las(ss.str());
  EXPECT_EQ(f.header.version_minor, minor);
  EXPECT_EQ(f.header.point_format, format);
  EXPECT_EQ(f.header.point_count, 500u);
  const LasPoints& r = f.points;
  ASSERT_EQ(r.size(), 500u);
  for (std::size_t i = 0; i < 500; ++i) {
    ASSERT_LT((r.xyz[i] - p.xyz[i]).cwiseAbs().maxCoeff(), 0.5e-3 + 1e-9) << i;
    ASSERT_EQ(r.intensity[i], p.intensity[i]);
    ASSERT_EQ(r.return_number[i], p.return_number[i]);
    ASSERT_EQ(r.number_of_returns[i], p.number_of_returns[i]);
    ASSERT_EQ(r.classification[i], p.classification[i]);
    ASSERT_EQ(r.flags[i], p.flags[i]) << i;
    ASSERT_NEAR(r.scan_angle_deg[i], p.scan_angle_deg[i], 1e-3);
    ASSERT_EQ(r.user_data[i], p.user_data[i]);
    ASSERT_EQ(r.point_source_id[i], p.point_source_id[i]);
  }
  EXPECT_EQ(r.gps_time, p.gps_time);
  EXPECT_EQ(r.rgb, p.rgb);
  EXPECT_EQ(r.nir, p.nir);
  // Header bounds are those of the stored (quantized) coordinates.
  Eigen::Vector3d lo = r.xyz[0], hi = r.xyz[0];
  for (const auto& x : r.xyz) {
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  EXPECT_EQ(f.header.min, lo);
  EXPECT_EQ(f.header.max, hi);
}

INSTANTIATE_TEST_SUITE_P(All, LasRoundTrip,
                         ::testing::Values(VersionFormat{2, 0}, VersionFormat{2, 1}, VersionFormat{2, 2},
                                           VersionFormat{2, 3}, VersionFormat{3, 1}, VersionFormat{4, 0},
                                           VersionFormat{4, 3}, VersionFormat{4, 6}, VersionFormat{4, 7},
                                           VersionFormat{4, 8}));

TEST(Las, WriterHeaderFieldsForLas14) {
  LasPoints p = random_points(1000, 4, true, false, false, false);
  p.xyz[17] = Eigen::Vector3d(355999.9996, 5654999.5, 39.25);  // the minimum
  LasWriteOptions o;
  o.wkt = "PROJCS[\"ETRS89 / UTM zone 32N\"]";
  o.epsg = 25832;
  std::stringstream ss;
  write_las(ss, p, o);
  const std::string s = ss.str();
  auto u16 = [&](std::size_t at) { std::uint16_t v; std::memcpy(&v, s.data() + at, 2); return v; };
  auto u32 = [&](std::size_t at) { std::uint32_t v; std::memcpy(&v, s.data() + at, 4); return v; };
  auto u64 = [&](std::size_t at) { std::uint64_t v; std::memcpy(&v, s.data() + at, 8); return v; };
  auto f64 = [&](std::size_t at) { double v; std::memcpy(&v, s.data() + at, 8); return v; };
  EXPECT_EQ(s.substr(0, 4), "LASF");
  EXPECT_EQ(u16(6) & 0x10, 0x10);  // WKT bit
  EXPECT_EQ(s[24], 1);
  EXPECT_EQ(s[25], 4);
  EXPECT_EQ(u16(94), 375);
  EXPECT_EQ(u32(100), 2u);  // WKT + GeoKeys
  EXPECT_EQ(static_cast<unsigned char>(s[104]), 6);
  EXPECT_EQ(u16(105), 30);
  EXPECT_EQ(u32(107), 0u);  // legacy count is 0 for format 6
  EXPECT_EQ(u64(247), 1000u);
  std::uint64_t by_return = 0;
  for (int k = 0; k < 15; ++k) by_return += u64(255 + 8 * k);
  EXPECT_EQ(by_return, 1000u);
  EXPECT_EQ(f64(131), 0.001);  // scale
  EXPECT_EQ(f64(155), 355999.0);  // offset = min rounded down to a metre
  EXPECT_EQ(f64(163), 5654999.0);
  EXPECT_EQ(f64(171), 39.0);
  EXPECT_EQ(s.substr(375 + 2, 15), "LASF_Projection");
  EXPECT_EQ(u16(375 + 18), 2112);
  EXPECT_EQ(s.substr(375 + 54, o.wkt.size()), o.wkt);
  EXPECT_EQ(u32(96), s.size() - 1000 * 30);  // point data right after the VLRs
  const LasFile f = parse_las(s);
  EXPECT_EQ(f.header.wkt, o.wkt);
  EXPECT_EQ(f.header.epsg, 25832);
  EXPECT_NEAR(f.points.xyz[17].x(), 355999.9996, 0.5e-3);
}

TEST(Las, StreamingChunksEqualTheWholeRead) {
  const LasPoints p = random_points(10000, 8, true, true, false, false);
  std::stringstream ss;
  write_las(ss, p);
  const std::string bytes = ss.str();
  const LasFile whole = parse_las(bytes);
  std::istringstream in(bytes);
  LasReader reader(in, "stream.las");
  EXPECT_EQ(reader.points_left(), 10000u);
  LasPoints chunk;
  std::size_t total = 0;
  while (const std::size_t k = reader.read(chunk, 999)) {
    ASSERT_EQ(chunk.size(), k);
    for (std::size_t i = 0; i < k; ++i) {
      ASSERT_EQ(chunk.xyz[i], whole.points.xyz[total + i]);
      ASSERT_EQ(chunk.rgb[i], whole.points.rgb[total + i]);
    }
    total += k;
  }
  EXPECT_EQ(total, 10000u);
  EXPECT_EQ(reader.points_left(), 0u);
}

TEST(Las, MapCloudThroughLasKeepsMillimetresAndLabels) {
  sensors::PointCloud m;
  for (int i = 0; i < 7; ++i) {
    m.xyz.emplace_back(100.123f * i, 250.5f - i, 3.25f * i);
    m.label.push_back(static_cast<std::uint8_t>(i));
    m.intensity.push_back(10.f * i);
  }
  const Eigen::Vector3d origin(356000.0, 5655000.0, 30.0);
  const auto path = (georeg::testing::test_temp_dir() / "map.las").string();
  LasWriteOptions o;
  o.wkt = "PROJCS[\"x\"]";
  write_las_cloud(path, m, origin, o);
  LasHeader h;
  const auto c = read_las_cloud(path, origin, &h);
  EXPECT_EQ(h.wkt, "PROJCS[\"x\"]");
  ASSERT_EQ(c.size(), 7u);
  for (int i = 0; i < 7; ++i) {
    EXPECT_LT((c.xyz[i] - m.xyz[i]).cwiseAbs().maxCoeff(), 0.5e-3f + 1e-4f) << i;
    EXPECT_EQ(c.label[i], m.label[i]) << i;
    EXPECT_EQ(c.intensity[i], m.intensity[i]);
  }
  const LasFile f = read_las(path);
  EXPECT_EQ(f.points.classification[2], 6);  // building
  EXPECT_EQ(f.points.classification[1], 2);  // ground
  std::filesystem::remove(path);
  EXPECT_EQ(label_from_asprs_class(4), sensors::Label::kVegetation);
  EXPECT_EQ(label_from_asprs_class(9), sensors::Label::kOther);
}

TEST(Las, WriterRejectsWhatItCannotStore) {
  std::stringstream ss;
  LasPoints p = random_points(3, 1, false, false, false, true);
  LasWriteOptions o12;
  o12.version_minor = 2;
  p.classification[1] = 40;
  EXPECT_THROW(write_las(ss, p, o12), std::invalid_argument);  // class > 31 in format 0
  p.classification[1] = 3;
  p.gps_time = {1, 2, 3};
  o12.point_format = 0;
  EXPECT_THROW(write_las(ss, p, o12), std::invalid_argument);  // GPS time would be lost
  o12.point_format = -1;
  o12.wkt = "GEOGCS[]";
  EXPECT_THROW(write_las(ss, p, o12), std::invalid_argument);  // WKT needs 1.4
  o12.wkt.clear();
  p.xyz[0].x() = std::nan("");
  EXPECT_THROW(write_las(ss, p, o12), std::invalid_argument);
  p.xyz[0].x() = 356000.0;
  o12.offset = Eigen::Vector3d(0, 0, 0);  // 5.6e6 m / 1 mm does not fit 32 bits
  EXPECT_THROW(write_las(ss, p, o12), std::invalid_argument);
  p.intensity.pop_back();
  EXPECT_THROW(write_las(ss, p), std::invalid_argument);
}

TEST(Las, EmptyFileRoundTrips) {
  std::stringstream ss;
  write_las(ss, LasPoints{});
  const LasFile f = parse_las(ss.str());
  EXPECT_EQ(f.header.point_count, 0u);
  EXPECT_EQ(f.points.size(), 0u);
}

// ---------------------------------------------------------------- bad input
std::string good_file() {
  std::stringstream ss;
  write_las(ss, random_points(10, 2, true, false, false, false));
  return ss.str();
}

template <class T>
std::string patched(std::string s, std::size_t at, T v) {
  std::memcpy(s.data() + at, &v, sizeof(T));
  return s;
}

TEST(LasErrors, SignatureVersionAndHeaderSize) {
  const std::string g = good_file();
  expect_input_error([&] { parse_las("LASX" + g.substr(4), "sig.las"); }, "sig.las", "byte 0", "expected 'LASF'");
  expect_input_error([&] { parse_las("", "e.las"); }, "e.las", "byte 0", "unexpected end of file");
  expect_input_error([&] { parse_las(g.substr(0, 100), "short.las"); }, "short.las", "byte 4", "227");
  expect_input_error([&] { parse_las(patched<std::uint8_t>(g, 25, 7), "v.las"); }, "v.las", "byte 24", "version 1.7");
  expect_input_error([&] { parse_las(patched<std::uint8_t>(g, 24, 2), "v.las"); }, "v.las", "byte 24", "version 2.4");
  expect_input_error([&] { parse_las(patched<std::uint16_t>(g, 94, 300), "hs.las"); }, "hs.las", "byte 94",
                     "smaller than the 375 bytes");
}

TEST(LasErrors, PointFormatAndRecordLength) {
  const std::string g = good_file();
  expect_input_error([&] { parse_las(patched<std::uint8_t>(g, 104, 4), "f.las"); }, "f.las", "byte 104",
                     "format 4 is not supported");
  expect_input_error([&] { parse_las(patched<std::uint8_t>(g, 104, 128 + 6), "laz.las"); }, "laz.las", "byte 104",
                     "LAZ");
  expect_input_error([&] { parse_las(patched<std::uint16_t>(g, 105, 29), "rl.las"); }, "rl.las", "byte 105",
                     "record length 29 is smaller than the 30 bytes of point format 6");
  // Format 6 in a LAS 1.2 file.
  std::stringstream ss;
  LasWriteOptions o;
  o.version_minor = 2;
  write_las(ss, random_points(2, 1, false, false, false, true), o);
  expect_input_error([&] { parse_las(patched<std::uint8_t>(ss.str(), 104, 6), "f6.las"); }, "f6.las", "byte 104",
                     "needs LAS 1.4");
}

TEST(LasErrors, OffsetsAndCountsAgainstTheFileSize) {
  const std::string g = good_file();
  expect_input_error([&] { parse_las(patched<std::uint32_t>(g, 96, 1u << 30), "off.las"); }, "off.las", "byte 96",
                     "beyond the end of the file");
  expect_input_error([&] { parse_las(patched<std::uint32_t>(g, 96, 100), "in.las"); }, "in.las", "byte 96",
                     "inside the header");
  expect_input_error([&] { parse_las(patched<std::uint64_t>(g, 247, 11), "cnt.las"); }, "cnt.las", "byte 96",
                     "truncated or wrong point count");
  expect_input_error([&] { parse_las(g.substr(0, g.size() - 1), "tr.las"); }, "tr.las", "byte 96", "truncated");
  expect_input_error([&] { parse_las(patched<std::uint64_t>(g, 247, ~std::uint64_t{0}), "of.las"); }, "of.las",
                     "byte 107", "overflows");
  expect_input_error([&] { parse_las(patched<std::uint32_t>(g, 107, 9), "leg.las"); }, "leg.las", "byte 107",
                     "legacy point count 9 disagrees");
  // A VLR announced but no room for it before the points.
  expect_input_error([&] { parse_las(patched<std::uint32_t>(g, 100, 1), "vlr.las"); }, "vlr.las", "byte 375",
                     "VLR 0 header (54 bytes) overruns the point data offset");
  // An EVLR announced beyond the end.
  std::string e = patched<std::uint32_t>(g, 243, 1);
  expect_input_error([&] { parse_las(patched<std::uint64_t>(e, 235, g.size() + 10), "evlr.las"); }, "evlr.las",
                     "byte 235", "start of the first EVLR");
}

TEST(LasErrors, VlrLengthOverrunsThePoints) {
  LasWriteOptions o;
  o.wkt = "GEOGCS[\"x\"]";
  std::stringstream ss;
  write_las(ss, random_points(3, 1, true, false, false, false), o);
  // The WKT VLR's length field (at header + 20) claims more than there is before the points.
  expect_input_error([&] { parse_las(patched<std::uint16_t>(ss.str(), 375 + 20, 5000), "vl.las"); }, "vl.las",
                     "byte 395", "overruns the point data offset");
}

TEST(LasErrors, NonFiniteScaleOffsetAndBounds) {
  const std::string g = good_file();
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  expect_input_error([&] { parse_las(patched(g, 139, 0.0), "s.las"); }, "s.las", "byte 139", "y scale factor");
  expect_input_error([&] { parse_las(patched(g, 147, nan), "s.las"); }, "s.las", "byte 147", "z scale factor");
  expect_input_error([&] { parse_las(patched(g, 131, 1e300), "s.las"); }, "s.las", "byte 131", "x scale factor");
  expect_input_error([&] { parse_las(patched(g, 163, inf), "o.las"); }, "o.las", "byte 163", "y offset is not finite");
  expect_input_error([&] { parse_las(patched(g, 179, nan), "b.las"); }, "b.las", "byte 179", "max x is not finite");
  expect_input_error([&] { parse_las(patched(g, 219, -inf), "b.las"); }, "b.las", "byte 219", "min z is not finite");
  expect_input_error([&] { parse_las(patched(g, 203, 1e9), "mm.las"); }, "mm.las", "byte 203", "min y");
}

}  // namespace
}  // namespace georeg::io

namespace georeg::io {
namespace {
// The fuzzing seeds (fuzz/make_corpus.py, assembled from the format
// descriptions, not by georeg) must all be valid files.
TEST(LasCorpus, FuzzSeedsAreValidFiles) {
  const std::filesystem::path dir = std::filesystem::path(GEOREG_SOURCE_DIR) / "fuzz" / "corpus" / "las";
  std::size_t n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    SCOPED_TRACE(e.path().string());
    EXPECT_NO_THROW(read_las(e.path().string()));
    ++n;
  }
  EXPECT_GE(n, 3u);
}
}  // namespace
}  // namespace georeg::io
