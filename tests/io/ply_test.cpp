// PLY reader/writer: round trips through every format, hand-made files that
// do not come from our writer (endianness, list skipping), and one test per
// class of bad input.
#include "common/temp_dir.h"
#include "common/expect_input_error.h"
#include "georeg/io/ply.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <random>
#include <sstream>

#include "georeg/common/error.h"

namespace georeg::io {
namespace {

sensors::PointCloud random_cloud(std::size_t n, unsigned seed, bool all_fields = true) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-50.f, 50.f);
  sensors::PointCloud c;
  for (std::size_t i = 0; i < n; ++i) {
    c.xyz.emplace_back(u(rng), u(rng), u(rng));
    if (all_fields) {
      c.time_s.push_back(0.1f * static_cast<float>(i) / static_cast<float>(n));
      c.ring.push_back(static_cast<std::uint16_t>(rng() % 128));
      c.label.push_back(static_cast<std::uint8_t>(rng() % sensors::kNumLabels));
      c.intensity.push_back(std::abs(u(rng)));
    }
  }
  return c;
}

using georeg::testing::expect_input_error;

PlyFile parse_ply(const std::string& bytes, const std::string& name = "mem.ply", const PlyReadOptions& o = {}) {
  std::istringstream in(bytes);
  return read_ply(in, name, o);
}

TEST(Ply, ScanRoundTripKeepsEveryFieldBitExact) {
  const auto c = random_cloud(1000, 7);
  std::stringstream ss;
  write_scan_ply(ss, c);
  const auto r = read_scan_ply(ss, "scan.ply");
  ASSERT_EQ(r.size(), c.size());
  for (std::size_t i = 0; i < c.size(); ++i) {
    ASSERT_EQ(r.xyz[i], c.xyz[i]) << i;
    ASSERT_EQ(r.time_s[i], c.time_s[i]);
    ASSERT_EQ(r.ring[i], c.ring[i]);
    ASSERT_EQ(r.label[i], c.label[i]);
    ASSERT_EQ(r.intensity[i], c.intensity[i]);
  }
}

TEST(Ply, ScanFileHasTheDatasetLayout) {
  const auto c = random_cloud(10, 3);
  std::stringstream ss;
  write_scan_ply(ss, c);
  const std::string s = ss.str();
  const std::string end = "end_header\n";
  const auto p = s.find(end);
  ASSERT_NE(p, std::string::npos);
  const std::string header = s.substr(0, p);
  EXPECT_EQ(header.rfind("ply\nformat binary_little_endian 1.0\n", 0), 0u);
  EXPECT_NE(header.find("element vertex 10\nproperty float x\nproperty float y\nproperty float z\n"
                        "property float t\nproperty ushort ring\nproperty uchar label\nproperty float intensity\n"),
            std::string::npos)
      << header;
  // x y z t intensity float32 + ring uint16 + label uint8 per point.
  EXPECT_EQ(s.size() - p - end.size(), 10u * (5 * 4 + 2 + 1));
  // First point's x, decoded by hand from little-endian bytes.
  const auto* b = reinterpret_cast<const unsigned char*>(s.data() + p + end.size());
  const std::uint32_t bits = b[0] | (b[1] << 8) | (b[2] << 16) | (std::uint32_t(b[3]) << 24);
  float x;
  std::memcpy(&x, &bits, 4);
  EXPECT_EQ(x, c.xyz[0].x());
}

TEST(Ply, ScanWithoutOptionalFieldsWritesOnlyXyz) {
  const auto c = random_cloud(5, 1, false);
  std::stringstream ss;
  write_scan_ply(ss, c);
  EXPECT_EQ(ss.str().find("property float t"), std::string::npos);
  const auto r = read_scan_ply(ss, "s.ply");
  EXPECT_EQ(r.size(), 5u);
  EXPECT_FALSE(r.has_time() || r.has_ring() || r.has_label() || r.has_intensity());
}

TEST(Ply, ScanFileOnDisk) {
  const auto path = (georeg::testing::test_temp_dir() / "scan.ply").string();
  const auto c = random_cloud(100, 11);
  write_scan_ply(path, c);
  const auto r = read_scan_ply(path);
  ASSERT_EQ(r.size(), 100u);
  EXPECT_EQ(r.xyz[99], c.xyz[99]);
  std::filesystem::remove(path);
  expect_input_error([&] { read_scan_ply(path); }, path, "", "cannot open");
}

PlyFile every_type_file(PlyFormat format) {
  PlyFile f;
  f.format = format;
  f.comments = {"made by  the test", "second"};
  f.obj_info = {"info"};
  PlyElement v;
  v.name = "vertex";
  v.count = 4;
  v.scalars.add(Column("c", std::vector<std::int8_t>{-128, -1, 0, 127}));
  v.scalars.add(Column("uc", std::vector<std::uint8_t>{0, 1, 200, 255}));
  v.scalars.add(Column("s", std::vector<std::int16_t>{-32768, -2, 3, 32767}));
  v.scalars.add(Column("us", std::vector<std::uint16_t>{0, 2, 40000, 65535}));
  v.scalars.add(Column("i", std::vector<std::int32_t>{std::numeric_limits<std::int32_t>::min(), -5, 6, 2147483647}));
  v.scalars.add(Column("ui", std::vector<std::uint32_t>{0, 7, 3000000000u, 4294967295u}));
  v.scalars.add(Column("f", std::vector<float>{-1.5f, 1e-30f, 3.4e38f, 0.1f}));
  v.scalars.add(Column("d", std::vector<double>{356123.4567891234, -1e300, 5e-324, 0.1}));
  PlyElement face;
  face.name = "face";
  face.count = 3;
  PlyListProperty l;
  l.name = "vertex_indices";
  l.count_type = ScalarType::kUInt8;
  l.item_type = ScalarType::kInt32;
  l.offsets = {0, 3, 3, 7};  // a triangle, an empty list, a quad
  l.items = {0, 1, 2, 3, 2, 1, 0};
  face.lists.push_back(l);
  face.scalars.add(Column("flags", std::vector<std::uint8_t>{9, 8, 7}));
  face.property_order = {"vertex_indices", "flags"};
  f.elements.push_back(std::move(v));
  f.elements.push_back(std::move(face));
  return f;
}

class PlyFormats : public ::testing::TestWithParam<PlyFormat> {};

TEST_P(PlyFormats, EveryScalarTypeAndListsRoundTripExactly) {
  const PlyFile f = every_type_file(GetParam());
  std::stringstream ss;
  write_ply(ss, f);
  const PlyFile r = parse_ply(ss.str());
  EXPECT_EQ(r.format, GetParam());
  EXPECT_EQ(r.comments, f.comments);
  EXPECT_EQ(r.obj_info, f.obj_info);
  ASSERT_EQ(r.elements.size(), 2u);
  const PlyElement& v = *r.find("vertex");
  ASSERT_EQ(v.count, 4u);
  ASSERT_EQ(v.scalars.num_columns(), 8u);
  for (const auto& col : f.elements[0].scalars.columns()) {
    const Column* got = v.scalars.find(col.name());
    ASSERT_NE(got, nullptr) << col.name();
    EXPECT_EQ(got->type(), col.type()) << col.name();
    for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(got->get(i), col.get(i)) << col.name() << " row " << i;
  }
  const PlyElement& face = *r.find("face");
  EXPECT_EQ(face.property_order, (std::vector<std::string>{"vertex_indices", "flags"}));
  ASSERT_EQ(face.lists.size(), 1u);
  EXPECT_EQ(face.lists[0].offsets, f.elements[1].lists[0].offsets);
  EXPECT_EQ(face.lists[0].items, f.elements[1].lists[0].items);
  EXPECT_EQ(face.scalars.at("flags").to_double(), (std::vector<double>{9, 8, 7}));
}

TEST_P(PlyFormats, SkippedElementsWithListsDoNotShiftLaterElements) {
  // face (with lists) comes BEFORE the element we want.
  PlyFile f = every_type_file(GetParam());
  std::swap(f.elements[0], f.elements[1]);
  std::stringstream ss;
  write_ply(ss, f);
  PlyReadOptions o;
  o.elements = {"vertex"};
  const PlyFile r = parse_ply(ss.str(), "m.ply", o);
  ASSERT_EQ(r.elements.size(), 1u);
  EXPECT_EQ(r.elements[0].name, "vertex");
  EXPECT_EQ(r.elements[0].scalars.at("d").get(0), 356123.4567891234);
  EXPECT_EQ(r.elements[0].scalars.at("c").get(0), -128);
}

INSTANTIATE_TEST_SUITE_P(All, PlyFormats,
                         ::testing::Values(PlyFormat::kAscii, PlyFormat::kBinaryLittleEndian,
                                           PlyFormat::kBinaryBigEndian));

TEST(Ply, HandWrittenAsciiCubeWithFaces) {
  // The example of the PLY description (Turk), with CRLF line ends and extra spaces.
  const std::string text =
      "ply\r\nformat ascii 1.0\r\ncomment made by Greg Turk\r\nelement vertex 8\r\n"
      "property float x\r\nproperty float y\r\nproperty float z\r\n"
      "element face 6\r\nproperty list uchar int vertex_index\r\nend_header\r\n"
      "0 0 0\r\n0 0 1\r\n0 1 1\r\n0 1 0\r\n1 0 0\r\n1 0 1\r\n1   1 1\r\n1 1 0\r\n"
      "4 0 1 2 3\r\n4 7 6 5 4\r\n4 0 4 5 1\r\n4 1 5 6 2\r\n4 2 6 7 3\r\n4 3 7 4 0\r\n";
  const PlyFile f = parse_ply(text);
  ASSERT_EQ(f.elements.size(), 2u);
  EXPECT_EQ(f.comments, std::vector<std::string>{"made by Greg Turk"});
  const auto& v = f.elements[0];
  EXPECT_EQ(v.scalars.at("x").to_double(), (std::vector<double>{0, 0, 0, 0, 1, 1, 1, 1}));
  EXPECT_EQ(v.scalars.at("z").to_double(), (std::vector<double>{0, 1, 1, 0, 0, 1, 1, 0}));
  const auto& l = f.elements[1].lists[0];
  EXPECT_EQ(l.offsets.back(), 24u);
  EXPECT_EQ(std::vector<double>(l.items.begin() + 4, l.items.begin() + 8), (std::vector<double>{7, 6, 5, 4}));
  const auto cloud = ply_to_cloud(f, "cube.ply");
  EXPECT_EQ(cloud.size(), 8u);
  EXPECT_EQ(cloud.xyz[6], Eigen::Vector3f(1, 1, 1));
}

TEST(Ply, HandMadeBigEndianBytes) {
  std::string s = "ply\nformat binary_big_endian 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                  "property double z\nproperty ushort ring\nend_header\n";
  const unsigned char body[] = {0x3F, 0xC0, 0x00, 0x00,                           // 1.5f
                                0xC0, 0x20, 0x00, 0x00,                           // -2.5f
                                0x40, 0x09, 0x21, 0xFB, 0x54, 0x44, 0x2D, 0x18,   // pi
                                0x01, 0x02};                                      // 258
  s.append(reinterpret_cast<const char*>(body), sizeof(body));
  const PlyFile f = parse_ply(s);
  const auto& t = f.elements[0].scalars;
  EXPECT_EQ(t.at("x").get(0), 1.5);
  EXPECT_EQ(t.at("y").get(0), -2.5);
  EXPECT_EQ(t.at("z").get(0), M_PI);
  EXPECT_EQ(t.at("ring").get(0), 258);
  EXPECT_EQ(t.at("z").type(), ScalarType::kFloat64);
}

TEST(Ply, SizedTypeNamesAndDoubleCoordinatesIntoCloud) {
  std::string s = "ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty float64 x\nproperty float64 y\n"
                  "property float64 z\nproperty uint8 label\nproperty uint32 t\nend_header\n";
  auto put = [&s](auto v) { s.append(reinterpret_cast<const char*>(&v), sizeof(v)); };
  put(1.25);
  put(-2.0);
  put(3.0);
  put(std::uint8_t{2});
  put(std::uint32_t{1000000});  // integer time column: nanoseconds
  put(4.0);
  put(5.0);
  put(6.0);
  put(std::uint8_t{1});
  put(std::uint32_t{50000000});
  std::istringstream in(s);
  const auto c = read_scan_ply(in, "typed.ply");
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c.xyz[0], Eigen::Vector3f(1.25f, -2.f, 3.f));
  EXPECT_EQ(c.label[1], 1);
  EXPECT_FLOAT_EQ(c.time_s[0], 1e-3f);
  EXPECT_FLOAT_EQ(c.time_s[1], 0.05f);
}

TEST(Ply, NonFinitePointsAreDroppedNotZeroed) {
  const std::string s = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                        "property float z\nend_header\n1 2 3\nnan 0 0\n4 inf 6\n";
  std::istringstream in(s);
  const auto c = read_scan_ply(in, "nan.ply");
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c.xyz[0], Eigen::Vector3f(1, 2, 3));
}

TEST(Ply, EmptyCloudRoundTrips) {
  sensors::PointCloud c;
  std::stringstream ss;
  write_scan_ply(ss, c);
  EXPECT_TRUE(read_scan_ply(ss, "e.ply").empty());
}

TEST(Ply, MapKeepsMillimetresInTheWorldCrs) {
  sensors::PointCloud m;
  m.xyz = {{0.001f, -0.002f, 0.5f}, {812.345f, 517.25f, 41.125f}};
  m.label = {2, 1};
  const MapPlyInfo info{Eigen::Vector3d(356000.0, 5655000.0, 0.0), "EPSG:25832"};
  const auto path = (georeg::testing::test_temp_dir() / "map.ply").string();
  write_map_ply(path, m, info);

  const PlyFile raw = read_ply(path);
  const auto& t = raw.elements[0].scalars;
  EXPECT_EQ(t.at("x").type(), ScalarType::kFloat64);
  EXPECT_EQ(t.at("x").get(1), 356000.0 + double(812.345f));
  EXPECT_EQ(t.at("y").get(0), 5655000.0 + double(-0.002f));
  EXPECT_EQ(t.at("label").get(0), 2);

  MapPlyInfo back;
  const auto r = read_map_ply(path, info.origin, &back);
  EXPECT_EQ(back.crs, "EPSG:25832");
  EXPECT_EQ(back.origin, info.origin);
  ASSERT_EQ(r.size(), 2u);
  // World coordinates near 5.6e6 m, back in the map frame to well below a micrometre.
  EXPECT_LT((r.xyz[0] - m.xyz[0]).norm(), 1e-6f);
  EXPECT_EQ(r.xyz[1], m.xyz[1]);  // exact: 356812.345f-ish needs only 33 bits
  EXPECT_EQ(r.label, m.label);
  // Another origin: still mm-exact after the double subtraction.
  const auto r2 = read_map_ply(path, Eigen::Vector3d(356800.0, 5655500.0, 40.0));
  EXPECT_NEAR(r2.xyz[1].x(), 12.345, 1e-4);
  EXPECT_NEAR(r2.xyz[1].y(), 17.25, 1e-4);
  EXPECT_NEAR(r2.xyz[1].z(), 1.125, 1e-4);
  std::filesystem::remove(path);
}

TEST(Ply, ElementsWithoutPropertiesCarryNoData) {
  const std::string s = "ply\nformat binary_little_endian 1.0\nelement nothing 1000000000000\nelement vertex 1\n"
                        "property float x\nproperty float y\nproperty float z\nend_header\n" +
                        std::string("\0\0\x80\x3f\0\0\0\x40\0\0\x40\x40", 12);
  const PlyFile f = parse_ply(s);
  ASSERT_EQ(f.elements.size(), 2u);
  EXPECT_EQ(f.elements[0].count, 1000000000000u);
  EXPECT_EQ(f.elements[1].scalars.at("z").get(0), 3.0);
  for (PlyFormat fmt : {PlyFormat::kAscii, PlyFormat::kBinaryBigEndian}) {
    PlyFile g = f;
    g.format = fmt;
    std::stringstream ss;
    write_ply(ss, g);  // must not loop over 10^12 empty rows
    EXPECT_EQ(parse_ply(ss.str()).elements[1].scalars.at("y").get(0), 2.0);
  }
}

TEST(Ply, WriterRejectsInconsistentTables) {
  PlyFile f;
  PlyElement v;
  v.name = "vertex";
  v.count = 3;
  v.scalars.add(Column("x", std::vector<float>{1, 2}));
  f.elements.push_back(v);
  std::stringstream ss;
  EXPECT_THROW(write_ply(ss, f), std::invalid_argument);
  f.elements[0].count = 2;
  f.elements[0].scalars.add(Column("big", std::vector<std::int64_t>{1, 2}));
  EXPECT_THROW(write_ply(ss, f), std::invalid_argument);
}

TEST(Column, ConversionsRoundAndClamp) {
  Column c("u8", ScalarType::kUInt8, 4);
  c.set(0, 300);
  c.set(1, -5);
  c.set(2, 2.6);
  c.set(3, std::nan(""));
  EXPECT_EQ(c.values<std::uint8_t>(), (std::vector<std::uint8_t>{255, 0, 3, 0}));
  EXPECT_THROW(c.values<float>(), std::logic_error);
  Column f("f", ScalarType::kFloat32, 1);
  f.set(0, 1e300);
  EXPECT_TRUE(std::isinf(f.get(0)));
  PointTable t;
  t.add(Column("a", std::vector<int>{1, 2}));
  EXPECT_THROW(t.add(Column("b", std::vector<int>{1})), std::invalid_argument);
  EXPECT_THROW(t.add(Column("a", std::vector<int>{1, 2})), std::invalid_argument);
}

// ---------------------------------------------------------------- bad input
const std::string kPlyHead = "ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty float x\n"
                          "property float y\nproperty float z\nend_header\n";

TEST(PlyErrors, BadMagic) {
  expect_input_error([] { parse_ply("PLY\nformat ascii 1.0\nend_header\n", "a.ply"); }, "a.ply", "line 1", "'ply'");
  expect_input_error([] { parse_ply("", "e.ply"); }, "e.ply", "line 1", "'ply'");
  // Binary garbage without a line break is not mistaken for a header.
  expect_input_error([] { parse_ply(std::string(100000, '\x01'), "g.ply"); }, "g.ply", "byte 0", "not a text header");
}

TEST(PlyErrors, HeaderLines) {
  expect_input_error([] { parse_ply("ply\nformat binary_middle_endian 1.0\nend_header\n", "f.ply"); }, "f.ply",
                     "line 2", "unknown format");
  expect_input_error([] { parse_ply("ply\nformat ascii 2.0\nend_header\n", "f.ply"); }, "f.ply", "line 2", "version");
  expect_input_error(
      [] { parse_ply("ply\nformat ascii 1.0\nelement vertex 1\nproperty float32x x\nend_header\n", "t.ply"); },
      "t.ply", "line 4", "unknown property type 'float32x'");
  expect_input_error([] { parse_ply("ply\nformat ascii 1.0\nproperty float x\nend_header\n", "p.ply"); }, "p.ply",
                     "line 3", "before any 'element'");
  expect_input_error([] { parse_ply("ply\nformat ascii 1.0\nelement vertex -3\nend_header\n", "c.ply"); }, "c.ply",
                     "line 3", "not a non-negative integer");
  expect_input_error([] { parse_ply("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n", "h.ply"); }, "h.ply",
                     "line 5", "end_header");
  expect_input_error(
      [] { parse_ply("ply\nformat ascii 1.0\nelement v 1\nproperty list float int i\nend_header\n1 2\n", "l.ply"); },
      "l.ply", "line 4", "integer type");
  expect_input_error(
      [] { parse_ply("ply\nformat ascii 1.0\nelement v 1\nproperty float x\nproperty float x\nend_header\n", "d.ply"); },
      "d.ply", "line 5", "duplicate property");
  expect_input_error([] { parse_ply("ply\nelement v 0\nend_header\n", "n.ply"); }, "n.ply", "line 3", "no 'format'");
  expect_input_error([] { parse_ply("ply\nformat ascii 1.0\nfoo bar\nend_header\n", "k.ply"); }, "k.ply", "line 3",
                     "unknown header keyword 'foo'");
}

TEST(PlyErrors, BinaryCountsDisagreeWithFileSize) {
  std::string one_point(12, '\0');
  // Declares 2 points (24 bytes), has 12: rejected before reading, naming the body start.
  const std::string body_at = "byte " + std::to_string(kPlyHead.size());
  expect_input_error([&] { parse_ply(kPlyHead + one_point, "trunc.ply"); }, "trunc.ply", body_at, "only 12 bytes are left");
  // Declares 2, has 3.
  expect_input_error([&] { parse_ply(kPlyHead + one_point + one_point + one_point, "long.ply"); }, "long.ply",
                     "byte " + std::to_string(kPlyHead.size() + 24), "12 bytes after the last element");
  // A huge count is rejected without allocating it.
  std::string huge = kPlyHead;
  huge.replace(huge.find("vertex 2"), 8, "vertex 999999999999");
  expect_input_error([&] { parse_ply(huge + one_point, "huge.ply"); }, "huge.ply", "byte", "truncated or count wrong");
}

TEST(PlyErrors, BinaryListCountBeyondFile) {
  std::string s = "ply\nformat binary_little_endian 1.0\nelement face 1\nproperty list uint int idx\nend_header\n";
  const std::uint32_t n = 1000000;
  s.append(reinterpret_cast<const char*>(&n), 4);
  s.append(8, '\0');
  expect_input_error([&] { parse_ply(s, "list.ply"); }, "list.ply", "byte", "declares 1000000 items");
}

TEST(PlyErrors, AsciiBadValuesNameTheLine) {
  const std::string h = "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty uchar label\nend_header\n";
  expect_input_error([&] { parse_ply(h + "1.0 2\n2.0 abc\n", "v.ply"); }, "v.ply", "line 8", "'abc' is not a valid uchar");
  expect_input_error([&] { parse_ply(h + "1.0 2\n2.0 256\n", "v.ply"); }, "v.ply", "line 8", "'256' is not a valid uchar");
  expect_input_error([&] { parse_ply(h + "1.0 2\n2.0 1.5\n", "v.ply"); }, "v.ply", "line 8", "not a valid uchar");
  expect_input_error([&] { parse_ply(h + "1.0 2\n", "v.ply"); }, "v.ply", "line", "unexpected end of file");
  expect_input_error([&] { parse_ply(h + "1 2\n3 4\n5 6\n", "v.ply"); }, "v.ply", "line 9", "after the last element");
  expect_input_error([&] { parse_ply(h + "1e39 2\n3 4\n", "v.ply"); }, "v.ply", "line 7", "not a valid float");
}

TEST(PlyErrors, ScanContentChecks) {
  auto scan = [](const std::string& s, const std::string& name) {
    std::istringstream in(s);
    return read_scan_ply(in, name);
  };
  expect_input_error(
      [&] { scan("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n1 2\n",
                 "noz.ply"); },
      "noz.ply", "field 'z'", "missing coordinate");
  expect_input_error([&] { scan("ply\nformat ascii 1.0\nelement face 0\nend_header\n", "nov.ply"); }, "nov.ply",
                     "field 'vertex'", "no element 'vertex'");
  const std::string h = "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
                        "property float z\nproperty uchar label\nproperty float ring\nend_header\n";
  expect_input_error([&] { scan(h + "0 0 0 1 2\n0 0 0 9 3\n", "lab.ply"); }, "lab.ply", "field 'label'",
                     "point 1: label 9");
  expect_input_error([&] { scan(h + "0 0 0 1 2.5\n0 0 0 1 3\n", "ring.ply"); }, "ring.ply", "field 'ring'",
                     "point 0: ring 2.5");
}

}  // namespace
}  // namespace georeg::io

namespace georeg::io {
namespace {
// The fuzzing seeds (fuzz/make_corpus.py, assembled from the format
// descriptions, not by georeg) must all be valid files.
TEST(PlyCorpus, FuzzSeedsAreValidFiles) {
  const std::filesystem::path dir = std::filesystem::path(GEOREG_SOURCE_DIR) / "fuzz" / "corpus" / "ply";
  std::size_t n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    SCOPED_TRACE(e.path().string());
    EXPECT_NO_THROW(read_ply(e.path().string()));
    ++n;
  }
  EXPECT_GE(n, 3u);
}
}  // namespace
}  // namespace georeg::io
