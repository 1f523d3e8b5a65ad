#include "georeg/bag/point_cloud2.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <numbers>

#include "common/expect_input_error.h"

namespace georeg::bag {
namespace {

using georeg::testing::expect_input_error;

sensors::PointCloud pc2_test_cloud() {
  sensors::PointCloud c;
  for (int i = 0; i < 50; ++i) {
    c.xyz.emplace_back(1.0f + 0.1f * float(i), -2.0f + 0.03f * float(i), 0.5f - 0.01f * float(i));
    c.time_s.push_back(0.002f * float(i));
    c.ring.push_back(std::uint16_t(i % 128));
    c.intensity.push_back(float(3 * i));
    c.label.push_back(std::uint8_t(i % 7));
  }
  return c;
}

/// A hand-made message of `n` points with fields at the given offsets.
struct Pc2Builder {
  MsgPointCloud2 m;
  Pc2Builder(std::uint32_t n, std::uint32_t step, std::vector<MsgPointField> fields, bool big_endian = false) {
    m.header.stamp = 100.0;
    m.width = n;
    m.point_step = step;
    m.row_step = n * step;
    m.fields = std::move(fields);
    m.is_bigendian = big_endian;
    m.data.assign(std::size_t(m.row_step), 0);
  }
  template <class T>
  void set(std::uint32_t i, std::uint32_t offset, T v) {
    std::uint8_t b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    if (m.is_bigendian) std::reverse(b, b + sizeof(T));
    std::memcpy(m.data.data() + i * m.point_step + offset, b, sizeof(T));
  }
};

TEST(PointCloud2, OusterLayoutRoundTripsEveryField) {
  const sensors::PointCloud c = pc2_test_cloud();
  MsgHeader h;
  h.stamp = 12.25;
  const MsgPointCloud2 m = encode_ouster_point_cloud2(c, h);
  EXPECT_EQ(m.point_step, 48u);
  ASSERT_EQ(m.data.size(), 48u * 50u);
  const DecodedCloud d = decode_point_cloud2(m, PointCloud2Config{}, "bag", "msg");
  EXPECT_DOUBLE_EQ(d.stamp, 12.25);
  ASSERT_EQ(d.cloud.size(), c.size());
  ASSERT_TRUE(d.cloud.has_time() && d.cloud.has_ring() && d.cloud.has_intensity() && d.cloud.has_label());
  for (std::size_t i = 0; i < c.size(); ++i) {
    EXPECT_EQ(d.cloud.xyz[i], c.xyz[i]);
    EXPECT_NEAR(d.cloud.time_s[i], c.time_s[i], 1e-9);  // ns on the wire
    EXPECT_EQ(d.cloud.ring[i], c.ring[i]);
    EXPECT_EQ(d.cloud.intensity[i], c.intensity[i]);
    EXPECT_EQ(d.cloud.label[i], c.label[i]);
  }
  EXPECT_FALSE(d.time_from_azimuth);
}

TEST(PointCloud2, VelodyneFloatSecondsBeforeTheHeaderMoveTheStampBack) {
  // Velodyne driver: x y z intensity (f32) ring (u16) time (f32 s), stamped at the sweep's end.
  Pc2Builder b(3, 22, {{"x", 0, 7, 1}, {"y", 4, 7, 1}, {"z", 8, 7, 1}, {"intensity", 12, 7, 1},
                       {"ring", 16, 4, 1}, {"time", 18, 7, 1}});
  const float times[] = {-0.1f, -0.05f, 0.0f};
  for (std::uint32_t i = 0; i < 3; ++i) {
    b.set(i, 0, 1.0f + float(i));
    b.set(i, 4, 2.0f);
    b.set(i, 8, 3.0f);
    b.set(i, 16, std::uint16_t(i + 5));
    b.set(i, 18, times[i]);
  }
  const DecodedCloud d = decode_point_cloud2(b.m, PointCloud2Config{}, "bag", "msg");
  EXPECT_NEAR(d.stamp, 100.0 - 0.1, 1e-7);
  ASSERT_EQ(d.cloud.size(), 3u);
  EXPECT_NEAR(d.cloud.time_s[0], 0.0, 1e-7);
  EXPECT_NEAR(d.cloud.time_s[1], 0.05, 1e-7);
  EXPECT_NEAR(d.cloud.time_s[2], 0.1, 1e-7);
  EXPECT_EQ(d.cloud.ring[2], 7);
  EXPECT_FLOAT_EQ(d.cloud.xyz[1].x(), 2.0f);
}

TEST(PointCloud2, BigEndianDoublesAndAbsoluteTimes) {
  Pc2Builder b(2, 32, {{"x", 0, 8, 1}, {"y", 8, 8, 1}, {"z", 16, 8, 1}, {"timestamp", 24, 8, 1}}, true);
  b.set(0, 0, 4.5);
  b.set(0, 8, -1.25);
  b.set(0, 16, 0.75);
  b.set(0, 24, 100.02);
  b.set(1, 0, 1.0);
  b.set(1, 24, 100.07);
  PointCloud2Config c;
  c.point_time = PointTime::kAbsolute;
  const DecodedCloud d = decode_point_cloud2(b.m, c, "bag", "msg");
  ASSERT_EQ(d.cloud.size(), 2u);
  EXPECT_FLOAT_EQ(d.cloud.xyz[0].x(), 4.5f);
  EXPECT_FLOAT_EQ(d.cloud.xyz[0].y(), -1.25f);
  EXPECT_FLOAT_EQ(d.cloud.xyz[0].z(), 0.75f);
  EXPECT_DOUBLE_EQ(d.stamp, 100.0);
  EXPECT_NEAR(d.cloud.time_s[0], 0.02, 1e-6);
  EXPECT_NEAR(d.cloud.time_s[1], 0.07, 1e-6);
}

TEST(PointCloud2, NanAndNoReturnPointsAreDroppedAndCounted) {
  sensors::PointCloud c = pc2_test_cloud();
  c.xyz[3] = Eigen::Vector3f(NAN, 0.0f, 1.0f);
  c.xyz[7] = Eigen::Vector3f(1.0f, INFINITY, 1.0f);
  c.xyz[9] = Eigen::Vector3f::Zero();
  const DecodedCloud d = decode_point_cloud2(encode_ouster_point_cloud2(c, {}), PointCloud2Config{}, "bag", "m");
  EXPECT_EQ(d.dropped_non_finite, 2u);
  EXPECT_EQ(d.dropped_no_return, 1u);
  ASSERT_EQ(d.cloud.size(), c.size() - 3);
  EXPECT_EQ(d.cloud.xyz[3], c.xyz[4]);
  EXPECT_EQ(d.cloud.ring.size(), d.cloud.size());
}

TEST(PointCloud2, WithoutATimeFieldAnErrorOrTheAzimuthClock) {
  Pc2Builder b(4, 12, {{"x", 0, 7, 1}, {"y", 4, 7, 1}, {"z", 8, 7, 1}});
  // Four points a quarter turn apart, clockwise from +x: +x, -y, -x, +y.
  const float xy[4][2] = {{5, 0}, {0, -5}, {-5, 0}, {0, 5}};
  for (std::uint32_t i = 0; i < 4; ++i) {
    b.set(i, 0, xy[i][0]);
    b.set(i, 4, xy[i][1]);
  }
  expect_input_error([&] { decode_point_cloud2(b.m, PointCloud2Config{}, "f.bag", "topic /p, message 3"); },
                     "f.bag", "message 3", "without a per-point time field");
  PointCloud2Config c;
  c.missing_time = MissingPointTime::kAzimuth;
  c.scan_period_s = 0.1;
  const DecodedCloud d = decode_point_cloud2(b.m, c, "f.bag", "m");
  EXPECT_TRUE(d.time_from_azimuth);
  ASSERT_EQ(d.cloud.size(), 4u);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(d.cloud.time_s[i], 0.025 * i, 1e-6) << i;
  c.rotation = Rotation::kCounterClockwise;
  const DecodedCloud ccw = decode_point_cloud2(b.m, c, "f.bag", "m");
  EXPECT_NEAR(ccw.cloud.time_s[1], 0.075, 1e-6);
  EXPECT_NEAR(ccw.cloud.time_s[3], 0.025, 1e-6);
}

TEST(PointCloud2, BrokenLayoutsNameTheMessageAndField) {
  Pc2Builder no_z(1, 8, {{"x", 0, 7, 1}, {"y", 4, 7, 1}});
  expect_input_error([&] { decode_point_cloud2(no_z.m, {}, "f.bag", "message 0"); }, "f.bag", "message 0",
                     "without x, y and z");
  Pc2Builder beyond(1, 12, {{"x", 0, 7, 1}, {"y", 4, 7, 1}, {"z", 10, 7, 1}});
  expect_input_error([&] { decode_point_cloud2(beyond.m, {}, "f.bag", "message 1"); }, "f.bag", "field 'z'",
                     "beyond point_step 12");
  Pc2Builder bad_type(1, 12, {{"x", 0, 7, 1}, {"y", 4, 7, 1}, {"z", 8, 9, 1}});
  expect_input_error([&] { decode_point_cloud2(bad_type.m, {}, "f.bag", "message 2"); }, "f.bag", "field 'z'",
                     "unknown PointField datatype 9");
  Pc2Builder short_data(4, 12, {{"x", 0, 7, 1}, {"y", 4, 7, 1}, {"z", 8, 7, 1}});
  short_data.m.data.resize(40);
  expect_input_error([&] { decode_point_cloud2(short_data.m, {}, "f.bag", "message 3"); }, "f.bag", "message 3",
                     "shorter than height 1 x row_step 48");
}

}  // namespace
}  // namespace georeg::bag
