// Ouster captures: metadata JSON, pcap reader, lidar/IMU packets, frames, XYZ
// and the dataset import, on the real OS-0-128 capture of the ouster-sdk test
// data and on packets built byte by byte.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "common/expect_input_error.h"
#include "common/md5.h"
#include "common/temp_dir.h"
#include "georeg/common/error.h"
#include "georeg/io/dataset.h"
#include "georeg/io/ouster_import.h"
#include "georeg/io/ouster_metadata.h"
#include "georeg/io/ouster_packet.h"
#include "georeg/io/ouster_scan.h"
#include "georeg/io/pcap.h"

namespace georeg::io {
namespace {

const std::string kOusterDir = std::string(GEOREG_SHARED_DATA_DIR) + "/lidar/";
const std::string kOusterPcap = kOusterDir + "OS-0-128-U1_v2.3.0_1024x10.pcap";
const std::string kOusterMeta = kOusterDir + "OS-0-128-U1_v2.3.0_1024x10.json";
const std::string kOusterDigest = kOusterDir + "OS-0-128-U1_v2.3.0_1024x10_digest.json";

std::string ouster_slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

double ouster_deg(double rad) { return rad * 180.0 / std::numbers::pi; }

// The real capture decoded once for all tests of this process.
struct OusterRealCapture {
  OusterMetadata meta;
  OusterCaptureStats stats;
  std::vector<OusterFrame> frames;
  std::vector<OusterImuPacket> imu;
};
const OusterRealCapture& ouster_real_capture() {
  static const OusterRealCapture c = [] {
    OusterRealCapture r;
    r.meta = read_ouster_metadata(kOusterMeta);
    r.stats = read_ouster_capture(
        kOusterPcap, r.meta, [&](OusterFrame&& f) { r.frames.push_back(std::move(f)); },
        [&](const OusterImuPacket& p) { r.imu.push_back(p); });
    return r;
  }();
  return c;
}

// ---- byte builders ----------------------------------------------------------
template <class T>
void ouster_put(std::vector<std::uint8_t>& b, std::size_t at, T v) {
  if (b.size() < at + sizeof v) b.resize(at + sizeof v);
  std::memcpy(b.data() + at, &v, sizeof v);
}
void ouster_put_be16(std::vector<std::uint8_t>& b, std::size_t at, std::uint16_t v) {
  b[at] = static_cast<std::uint8_t>(v >> 8);
  b[at + 1] = static_cast<std::uint8_t>(v);
}

OusterDataFormat ouster_small_format(OusterLidarProfile profile) {
  OusterDataFormat f;
  f.pixels_per_column = 4;
  f.columns_per_packet = 2;
  f.columns_per_frame = 8;
  f.column_window_first = 0;
  f.column_window_last = 7;
  f.pixel_shift_by_row = {0, 0, 0, 0};
  f.udp_profile_lidar = profile;
  return f;
}

// A metadata for the small format: row u has altitude alt[u], azimuth 0.
OusterMetadata ouster_small_meta(OusterLidarProfile profile, double n_mm) {
  OusterMetadata m;
  m.format = ouster_small_format(profile);
  m.beam_altitude_angles_deg = {30.0, 10.0, 0.0, -20.0};
  m.beam_azimuth_angles_deg = {0.0, 0.0, 0.0, 0.0};
  m.lidar_origin_to_beam_origin_mm = n_mm;
  m.prod_line = "TEST";
  m.lidar_mode = "8x10";
  m.rate_hz = 10.0;
  return m;
}

// ---- MD5 helper ---------------------------------------------------------------
TEST(OusterMd5, KnownVectors) {
  testing::Md5 a;
  EXPECT_EQ(a.hex(), "d41d8cd98f00b204e9800998ecf8427e");
  testing::Md5 b;
  b.update("abc", 3);
  EXPECT_EQ(b.hex(), "900150983cd24fb0d6963f7d28e17f72");
  testing::Md5 c;  // 80 bytes: crosses a block boundary; fed in two pieces
  const std::string s = "12345678901234567890123456789012345678901234567890123456789012345678901234567890";
  c.update(s.data(), 30);
  c.update(s.data() + 30, s.size() - 30);
  EXPECT_EQ(c.hex(), "57edf4a22be3c955ac49da2e2107b67a");
}

// ---- metadata -------------------------------------------------------------------
TEST(OusterMetadata, ReadsTheLegacyFlatLayout) {
  const OusterMetadata m = read_ouster_metadata(kOusterMeta);
  EXPECT_EQ(m.prod_line, "OS-0-128");
  EXPECT_EQ(m.lidar_mode, "1024x10");
  EXPECT_DOUBLE_EQ(m.rate_hz, 10.0);
  EXPECT_EQ(m.json_calibration_version, 4);
  EXPECT_EQ(m.format.pixels_per_column, 128);
  EXPECT_EQ(m.format.columns_per_packet, 16);
  EXPECT_EQ(m.format.columns_per_frame, 1024);
  EXPECT_EQ(m.format.column_window_first, 0);
  EXPECT_EQ(m.format.column_window_last, 1023);
  EXPECT_EQ(m.format.window_columns(), 1024);
  EXPECT_EQ(m.format.udp_profile_lidar, OusterLidarProfile::kRng15Rfl8Nir8);
  ASSERT_EQ(m.beam_altitude_angles_deg.size(), 128u);
  EXPECT_DOUBLE_EQ(m.beam_altitude_angles_deg.front(), 45.75);
  EXPECT_DOUBLE_EQ(m.beam_altitude_angles_deg.back(), -46.26);
  EXPECT_DOUBLE_EQ(m.beam_azimuth_angles_deg.front(), 11.24);
  EXPECT_EQ(m.format.pixel_shift_by_row.front(), 64);
  EXPECT_DOUBLE_EQ(m.lidar_origin_to_beam_origin_mm, 27.67);
  EXPECT_DOUBLE_EQ(m.lidar_to_sensor_transform(0, 0), -1.0);
  EXPECT_DOUBLE_EQ(m.lidar_to_sensor_transform(2, 3), 36.18);
  EXPECT_DOUBLE_EQ(m.imu_to_sensor_transform(1, 3), -11.775);
  EXPECT_EQ(m.udp_port_lidar, 7502);
  EXPECT_EQ(m.udp_port_imu, 7503);
}

TEST(OusterMetadata, ReadsTheNestedLayoutLikeTheFlatOne) {
  const auto flat = nlohmann::json::parse(ouster_slurp(kOusterMeta));
  nlohmann::json nested;
  nested["beam_intrinsics"] = {{"beam_altitude_angles", flat["beam_altitude_angles"]},
                               {"beam_azimuth_angles", flat["beam_azimuth_angles"]},
                               {"lidar_origin_to_beam_origin_mm", flat["lidar_origin_to_beam_origin_mm"]}};
  nested["lidar_data_format"] = flat["data_format"];
  nested["config_params"] = {{"lidar_mode", flat["lidar_mode"]},
                             {"udp_port_lidar", 7602},
                             {"udp_port_imu", flat["udp_port_imu"]}};
  nested["sensor_info"] = {{"prod_line", flat["prod_line"]}};
  nested["lidar_intrinsics"] = {{"lidar_to_sensor_transform", flat["lidar_to_sensor_transform"]}};
  nested["imu_intrinsics"] = {{"imu_to_sensor_transform", flat["imu_to_sensor_transform"]}};
  const OusterMetadata a = read_ouster_metadata(kOusterMeta);
  const OusterMetadata b = parse_ouster_metadata(nested.dump(), "nested.json");
  EXPECT_EQ(b.beam_altitude_angles_deg, a.beam_altitude_angles_deg);
  EXPECT_EQ(b.beam_azimuth_angles_deg, a.beam_azimuth_angles_deg);
  EXPECT_EQ(b.format.pixel_shift_by_row, a.format.pixel_shift_by_row);
  EXPECT_EQ(b.format.udp_profile_lidar, a.format.udp_profile_lidar);
  EXPECT_EQ(b.lidar_to_sensor_transform, a.lidar_to_sensor_transform);
  EXPECT_EQ(b.imu_to_sensor_transform, a.imu_to_sensor_transform);
  EXPECT_EQ(b.udp_port_lidar, 7602);
  EXPECT_EQ(b.prod_line, "OS-0-128");
}

TEST(OusterMetadata, BadFieldsNameTheField) {
  const auto good = nlohmann::json::parse(ouster_slurp(kOusterMeta));
  auto short_table = good;
  short_table["beam_altitude_angles"].erase(0);
  testing::expect_input_error([&] { parse_ouster_metadata(short_table.dump(), "m.json"); }, "m.json",
                              "field 'beam_altitude_angles'", "expected 128 numbers, got 127");
  auto text_angle = good;
  text_angle["beam_azimuth_angles"][5] = "3.9";
  testing::expect_input_error([&] { parse_ouster_metadata(text_angle.dump(), "m.json"); }, "m.json",
                              "field 'beam_azimuth_angles'", "entry 5");
  auto no_mode = good;
  no_mode.erase("lidar_mode");
  testing::expect_input_error([&] { parse_ouster_metadata(no_mode.dump(), "m.json"); }, "m.json",
                              "field 'lidar_mode'", "missing");
  auto bad_mode = good;
  bad_mode["lidar_mode"] = "1024by10";
  testing::expect_input_error([&] { parse_ouster_metadata(bad_mode.dump(), "m.json"); }, "m.json",
                              "field 'lidar_mode'", "1024x10");
  auto profile = good;
  profile["data_format"]["udp_profile_lidar"] = "RNG19_RFL8_SIG16_NIR16_DUAL";
  testing::expect_input_error([&] { parse_ouster_metadata(profile.dump(), "m.json"); }, "m.json",
                              "field 'udp_profile_lidar'", "LEGACY, RNG15_RFL8_NIR8 or RNG19_RFL8_SIG16_NIR16");
  auto transform = good;
  transform["lidar_to_sensor_transform"][12] = 1.0;
  testing::expect_input_error([&] { parse_ouster_metadata(transform.dump(), "m.json"); }, "m.json",
                              "field 'lidar_to_sensor_transform'", "homogeneous");
  auto packet = good;
  packet["data_format"]["columns_per_packet"] = 15;
  testing::expect_input_error([&] { parse_ouster_metadata(packet.dump(), "m.json"); }, "m.json",
                              "field 'columns_per_packet'", "divisor");
  testing::expect_input_error([&] { parse_ouster_metadata("{\"a\": [1,", "m.json"); }, "m.json", "byte",
                              "not valid JSON");
}

TEST(OusterMetadata, BeamIntrinsicsAloneNeedNoPacketFormat) {
  auto beams = nlohmann::json::parse(ouster_slurp(kOusterMeta));
  beams.erase("data_format");
  const OusterBeamIntrinsics b = parse_ouster_beam_intrinsics(beams.dump(), "b.json");
  EXPECT_EQ(b.beam_altitude_angles_deg.size(), 128u);
  EXPECT_DOUBLE_EQ(b.beam_altitude_angles_deg.front(), 45.75);
  EXPECT_DOUBLE_EQ(b.lidar_origin_to_beam_origin_mm, 27.67);
  EXPECT_EQ(b.columns, 1024);
  EXPECT_DOUBLE_EQ(b.rate_hz, 10.0);
  EXPECT_EQ(b.prod_line, "OS-0-128");
  // ... and the full reader still wants it.
  testing::expect_input_error([&] { parse_ouster_metadata(beams.dump(), "b.json"); }, "b.json", "field 'data_format'",
                              "expected an object");
  auto steep = beams;
  steep["beam_altitude_angles"][3] = 95.0;
  testing::expect_input_error([&] { parse_ouster_beam_intrinsics(steep.dump(), "b.json"); }, "b.json",
                              "field 'beam_altitude_angles[3]'", "[-90, 90]");
}

// ---- the real capture -------------------------------------------------------------
TEST(OusterCapture, RealPcapHasOneCompleteFrameAndImuPackets) {
  const OusterRealCapture& c = ouster_real_capture();
  EXPECT_EQ(c.stats.pcap.records, 74u);
  EXPECT_EQ(c.stats.pcap.fragments, 0u);  // captured with jumbo frames: 8448-byte datagrams, not fragmented
  EXPECT_EQ(c.stats.lidar_packets, 64u);
  EXPECT_EQ(c.stats.imu_packets, 10u);
  EXPECT_EQ(c.stats.other_port_datagrams, 0u);
  ASSERT_EQ(c.frames.size(), 1u);
  const OusterFrame& f = c.frames[0];
  EXPECT_EQ(f.frame_id, 1491u);
  EXPECT_EQ(f.packets, 64u);
  EXPECT_EQ(f.columns_received, 1024u);
  EXPECT_TRUE(f.complete);
  EXPECT_EQ(c.stats.frames.complete_frames, 1u);
  // column timestamps increase strictly with the measurement id, ~1/(10 Hz · 1024) apart
  for (std::size_t m = 1; m < 1024; ++m) ASSERT_GT(f.timestamp_ns[m], f.timestamp_ns[m - 1]) << m;
  const double span_s = static_cast<double>(f.timestamp_ns[1023] - f.timestamp_ns[0]) * 1e-9;
  EXPECT_NEAR(span_s, 0.1 * 1023.0 / 1024.0, 1e-3);
  // IMU: standing still, about 1 g
  ASSERT_EQ(c.imu.size(), 10u);
  for (const auto& p : c.imu) {
    EXPECT_NEAR(p.accel_g.norm(), 1.0, 0.1);
    EXPECT_LT(p.gyro_deg_s.norm(), 5.0);
    // same sensor clock as the lidar: within 0.2 s of the revolution's start
    EXPECT_NEAR(static_cast<double>(p.gyro_ts_ns), static_cast<double>(f.timestamp_ns[0]), 0.2e9);
  }
}

TEST(OusterCapture, FieldsMatchTheSdkDigest) {
  // ouster-sdk's StreamDigest: scans[i][F] = MD5 of LidarScan field F (H×W,
  // staggered, row-major; RANGE uint32 mm, REFLECTIVITY uint8, NEAR_IR uint16),
  // TIMESTAMP the W column timestamps as uint64; packet_hash[F] = MD5 over the
  // packets of each packet's H×C field image.
  const auto digest = nlohmann::json::parse(ouster_slurp(kOusterDigest));
  const auto& scan = digest["scans"][0];
  const OusterRealCapture& c = ouster_real_capture();
  const OusterFrame& f = c.frames.at(0);
  EXPECT_EQ(std::to_string(f.frame_id), scan["FRAME_ID"].get<std::string>());
  EXPECT_EQ(testing::md5_hex(f.range_mm), scan["RANGE"].get<std::string>());
  EXPECT_EQ(testing::md5_hex(f.timestamp_ns), scan["TIMESTAMP"].get<std::string>());
  EXPECT_EQ(testing::md5_hex(f.near_ir), scan["NEAR_IR"].get<std::string>());
  const std::vector<std::uint8_t> refl8(f.reflectivity.begin(), f.reflectivity.end());
  EXPECT_EQ(testing::md5_hex(refl8), scan["REFLECTIVITY"].get<std::string>());
  std::vector<std::uint16_t> mid(1024);
  for (std::size_t m = 0; m < mid.size(); ++m) mid[m] = static_cast<std::uint16_t>(m);
  EXPECT_EQ(testing::md5_hex(mid), scan["MEASUREMENT_ID"].get<std::string>());

  // per-packet RANGE images
  const auto format = OusterPacketFormat::from(c.meta.format);
  PcapReader pcap(kOusterPcap);
  PcapUdpDatagram d;
  testing::Md5 packet_range;
  std::vector<std::uint32_t> img(format.pixels_per_column * format.columns_per_packet);
  while (pcap.next(d)) {
    if (d.dst_port != c.meta.udp_port_lidar) continue;
    const auto p = decode_ouster_lidar_packet(d.payload, format, 1024, kOusterPcap, d.record_offset);
    EXPECT_EQ(p.packet_type, 1u);
    for (std::size_t col = 0; col < format.columns_per_packet; ++col)
      for (std::size_t u = 0; u < format.pixels_per_column; ++u)
        img[u * format.columns_per_packet + col] = p.range_mm[col * format.pixels_per_column + u];
    packet_range.update(img.data(), img.size() * sizeof(std::uint32_t));
  }
  EXPECT_EQ(packet_range.hex(), digest["packet_hash"]["RANGE"].get<std::string>());
}

TEST(OusterCapture, RingElevationsMatchTheBeamTable) {
  const OusterRealCapture& c = ouster_real_capture();
  const OusterXyzTable xyz = make_ouster_xyz_table(c.meta);
  OusterScanStats st;
  const sensors::Scan scan = ouster_frame_to_scan(c.frames.at(0), xyz, OusterScanConfig{}, st);
  ASSERT_EQ(scan.cloud.size(), st.points);
  EXPECT_EQ(st.points + st.dropped_zero_range, 128u * 1024u);
  EXPECT_GT(st.points, 90000u);
  ASSERT_TRUE(scan.cloud.has_ring() && scan.cloud.has_time() && scan.cloud.has_intensity());
  // Undo what the decoder applied, independently of its table: sensor -> lidar
  // frame (lidar_to_sensor_transform is a rotation about z plus a z offset),
  // then remove the beam-origin offset n·[cos θ_e, sin θ_e, 0]. θ_e is not
  // stored per point; it follows from the azimuth of q = p_L − offset, which is
  // θ_e + θ_a exactly, by a fixed-point iteration (converges by a factor n/r).
  const Eigen::Matrix4d T = c.meta.lidar_to_sensor_transform;
  const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
  const Eigen::Vector3d t = T.topRightCorner<3, 1>() * 1e-3;
  const double n = c.meta.lidar_origin_to_beam_origin_mm * 1e-3;
  std::vector<double> worst(128, 0.0);
  std::vector<std::size_t> count(128, 0);
  for (std::size_t i = 0; i < scan.cloud.size(); ++i) {
    const Eigen::Vector3d pL = R.transpose() * (scan.cloud.xyz[i].cast<double>() - t);
    const int u = scan.cloud.ring[i];
    const double theta_a = -c.meta.beam_azimuth_angles_deg[u] * std::numbers::pi / 180.0;
    Eigen::Vector3d q = pL;
    for (int it = 0; it < 6; ++it) {
      const double theta_e = std::atan2(q.y(), q.x()) - theta_a;
      q = pL - n * Eigen::Vector3d(std::cos(theta_e), std::sin(theta_e), 0.0);
    }
    if (q.norm() < 0.1) continue;  // float xyz keeps the angle to < 0.001° beyond 0.1 m
    const double elev = ouster_deg(std::atan2(q.z(), std::hypot(q.x(), q.y())));
    worst[u] = std::max(worst[u], std::abs(elev - c.meta.beam_altitude_angles_deg[u]));
    ++count[u];
  }
  // Without the beam-origin correction the steep rings miss by > 0.3° at 2 m;
  // with adjacent rings ~0.7° apart, a ring mix-up fails too.
  for (int u = 0; u < 128; ++u) {
    EXPECT_GT(count[u], 0u) << "ring " << u;
    EXPECT_LT(worst[u], 0.05) << "ring " << u;
  }
  // per-point time: within the revolution, the same for a column's points
  for (float ts : scan.cloud.time_s) {
    ASSERT_GE(ts, 0.0f);
    ASSERT_LT(ts, 0.1f);
  }
}

// Deterministic RANSAC plane z = a x + b y + c through points below the sensor.
TEST(OusterCapture, GroundPlaneTwoMetresBelowTheSensor) {
  const OusterRealCapture& c = ouster_real_capture();
  OusterScanStats st;
  const sensors::Scan scan = ouster_frame_to_scan(c.frames.at(0), make_ouster_xyz_table(c.meta), OusterScanConfig{}, st);
  std::vector<Eigen::Vector3d> low;
  for (const auto& p : scan.cloud.xyz)
    if (p.z() < -1.0f) low.push_back(p.cast<double>());
  ASSERT_GT(low.size(), 10000u);
  constexpr double kInlier = 0.05;  // [m]
  std::uint64_t lcg = 12345;
  auto pick = [&] {
    lcg = lcg * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<std::size_t>((lcg >> 33) % low.size());
  };
  std::size_t best = 0;
  Eigen::Vector3d best_n = Eigen::Vector3d::UnitZ();
  double best_d = 0.0;
  for (int it = 0; it < 200; ++it) {
    const Eigen::Vector3d a = low[pick()], b = low[pick()], q = low[pick()];
    Eigen::Vector3d nrm = (b - a).cross(q - a);
    if (nrm.norm() < 1e-6) continue;
    nrm.normalize();
    const double dist = -nrm.dot(a);
    std::size_t in = 0;
    for (const auto& p : low) in += std::abs(nrm.dot(p) + dist) < kInlier;
    if (in > best) {
      best = in;
      best_n = nrm.z() < 0 ? -nrm : nrm;
      best_d = nrm.z() < 0 ? -dist : dist;
    }
  }
  const double height = best_d;  // distance of the sensor origin above the plane
  const double tilt = ouster_deg(std::acos(std::abs(best_n.z())));
  std::printf("ground plane: %zu of %zu low points within %.2f m, sensor %.3f m above it, normal tilted %.2f deg\n",
              best, low.size(), kInlier, height, tilt);
  EXPECT_GT(best, 10000u);
  EXPECT_GT(height, 1.7);
  EXPECT_LT(height, 2.3);
  EXPECT_LT(tilt, 5.0);
  // Not asserted: the IMU's gravity direction is 6-8° off this normal
  // (accel x ≈ 0.12 g in all 10 samples): an accelerometer bias or a sloping
  // ground; one frame cannot tell.
  const Eigen::Vector3d g = c.imu.at(0).accel_g.cast<double>().normalized();
  std::printf("IMU gravity vs ground normal: %.2f deg\n", ouster_deg(std::acos(std::clamp(g.dot(best_n), -1.0, 1.0))));
}

// ---- hand-made packets ---------------------------------------------------------------
TEST(OusterPacket, DecodesALegacyPacketBuiltByHand) {
  const auto fmt = OusterPacketFormat::from(ouster_small_format(OusterLidarProfile::kLegacy));
  ASSERT_EQ(fmt.column_size(), 16u + 4u * 12u + 4u);
  std::vector<std::uint8_t> b(fmt.packet_size(), 0);
  for (std::size_t c = 0; c < 2; ++c) {
    const std::size_t col = c * fmt.column_size();
    ouster_put<std::uint64_t>(b, col, 1000000000ull + 12500000ull * c);  // timestamp [ns]
    ouster_put<std::uint16_t>(b, col + 8, static_cast<std::uint16_t>(6 + c));  // measurement id
    ouster_put<std::uint16_t>(b, col + 10, 77);                              // frame id
    ouster_put<std::uint32_t>(b, col + 12, static_cast<std::uint32_t>(67584 + c * 11264));  // encoder
    for (std::size_t u = 0; u < 4; ++u) {
      const std::size_t px = col + 16 + u * 12;
      // range 20 bits; the top 12 bits of the word carry other data and must be masked
      ouster_put<std::uint32_t>(b, px, 0xabc00000u | static_cast<std::uint32_t>(1000 * (u + 1) + c));
      ouster_put<std::uint16_t>(b, px + 4, static_cast<std::uint16_t>(10 + u));   // reflectivity
      ouster_put<std::uint16_t>(b, px + 6, static_cast<std::uint16_t>(200 + u));  // signal
      ouster_put<std::uint16_t>(b, px + 8, static_cast<std::uint16_t>(3000 + u)); // near ir
    }
    ouster_put<std::uint32_t>(b, col + 16 + 48, c == 0 ? 0xffffffffu : 0u);  // status: column 1 invalid
  }
  const auto p = decode_ouster_lidar_packet(b, fmt, 8, "hand.pcap", 0);
  EXPECT_EQ(p.frame_id, 77u);
  ASSERT_EQ(p.columns.size(), 2u);
  EXPECT_EQ(p.columns[0].timestamp_ns, 1000000000ull);
  EXPECT_EQ(p.columns[1].measurement_id, 7u);
  EXPECT_EQ(p.columns[1].encoder_count, 78848u);
  EXPECT_TRUE(p.columns[0].valid);
  EXPECT_FALSE(p.columns[1].valid);
  EXPECT_EQ(p.range_mm[0 * 4 + 2], 3000u);
  EXPECT_EQ(p.range_mm[1 * 4 + 3], 4001u);
  EXPECT_EQ(p.reflectivity[1], 11u);
  EXPECT_EQ(p.signal[2], 202u);
  EXPECT_EQ(p.near_ir[3], 3003u);

  // Frame: only the valid column lands; XYZ of row 2 (altitude 0, azimuth 0, n = 0):
  // m = 6 of W = 8 -> θ_e = 2π (1 − 6/8) = π/2 -> (0, r, 0).
  OusterFrameAssembler asm_(ouster_small_format(OusterLidarProfile::kLegacy));
  std::vector<OusterFrame> done;
  asm_.add(p, done);
  asm_.finish(done);
  ASSERT_EQ(done.size(), 1u);
  EXPECT_FALSE(done[0].complete);
  EXPECT_EQ(done[0].columns_received, 1u);
  EXPECT_EQ(done[0].range_mm[2 * 8 + 6], 3000u);
  const OusterMetadata meta = ouster_small_meta(OusterLidarProfile::kLegacy, 0.0);
  OusterScanStats st;
  OusterScanConfig cfg;
  cfg.intensity = OusterIntensity::kSignal;
  const auto scan = ouster_frame_to_scan(done[0], make_ouster_xyz_table(meta), cfg, st);
  ASSERT_EQ(scan.cloud.size(), 4u);
  EXPECT_NEAR(scan.stamp, 1.0, 1e-12);
  EXPECT_EQ(scan.cloud.ring[2], 2u);
  EXPECT_NEAR(scan.cloud.xyz[2].x(), 0.0f, 1e-6f);
  EXPECT_NEAR(scan.cloud.xyz[2].y(), 3.0f, 1e-6f);
  EXPECT_NEAR(scan.cloud.xyz[2].z(), 0.0f, 1e-6f);
  // row 0: altitude 30° -> z = r sin 30°
  EXPECT_NEAR(scan.cloud.xyz[0].z(), 1.0f * 0.5f, 1e-6f);
  EXPECT_FLOAT_EQ(scan.cloud.intensity[1], 201.0f);
}

TEST(OusterPacket, DecodesALowDataRatePacketBuiltByHand) {
  const auto fmt = OusterPacketFormat::from(ouster_small_format(OusterLidarProfile::kRng15Rfl8Nir8));
  ASSERT_EQ(fmt.packet_size(), 32u + 2u * (12u + 4u * 4u) + 32u);
  std::vector<std::uint8_t> b(fmt.packet_size(), 0);
  ouster_put<std::uint16_t>(b, 0, 1);    // packet type: lidar
  ouster_put<std::uint16_t>(b, 2, 513);  // frame id
  for (std::size_t c = 0; c < 2; ++c) {
    const std::size_t col = 32 + c * fmt.column_size();
    ouster_put<std::uint64_t>(b, col, 5000000000ull + 12207031ull * c);
    ouster_put<std::uint16_t>(b, col + 8, static_cast<std::uint16_t>(2 * c));  // measurement ids 0 and 2
    ouster_put<std::uint16_t>(b, col + 10, 1);                                  // status: valid
    for (std::size_t u = 0; u < 4; ++u) {
      const std::size_t px = col + 12 + u * 4;
      // 15-bit range in 8 mm units; bit 15 is a flag and must be masked
      const std::uint16_t r8 = static_cast<std::uint16_t>(u == 1 ? 0 : 125 * (u + 1) + c);
      ouster_put<std::uint16_t>(b, px, static_cast<std::uint16_t>(r8 | 0x8000u));
      b[px + 2] = static_cast<std::uint8_t>(40 + u);  // reflectivity
      b[px + 3] = static_cast<std::uint8_t>(5 + u);   // near ir / 16
    }
  }
  const auto p = decode_ouster_lidar_packet(b, fmt, 8, "hand.pcap", 0);
  EXPECT_EQ(p.packet_type, 1u);
  EXPECT_EQ(p.frame_id, 513u);
  EXPECT_EQ(p.columns[1].measurement_id, 2u);
  EXPECT_EQ(p.columns[1].frame_id, 513u);
  EXPECT_TRUE(p.columns[1].valid);
  EXPECT_EQ(p.range_mm[0], 1000u);           // 125 · 8 mm
  EXPECT_EQ(p.range_mm[1], 0u);              // no return
  EXPECT_EQ(p.range_mm[1 * 4 + 3], 4008u);   // 501 · 8 mm
  EXPECT_EQ(p.reflectivity[2], 42u);
  EXPECT_EQ(p.near_ir[3], 8u * 16u);
  EXPECT_EQ(p.signal[0], 0u);

  // with n = 27.67 mm: row 2 (altitude 0, azimuth 0) at m = 2, θ_e = 2π·6/8 = 3π/2
  // -> (r − n)·(0, −1, 0) + n·(0, −1, 0) = (0, −r, 0), exactly the range
  OusterFrameAssembler assembler(ouster_small_format(OusterLidarProfile::kRng15Rfl8Nir8));
  std::vector<OusterFrame> done;
  assembler.add(p, done);
  auto other = b;
  ouster_put<std::uint16_t>(other, 2, 514);  // next frame id closes frame 513
  assembler.add(decode_ouster_lidar_packet(other, fmt, 8, "hand.pcap", 0), done);
  ASSERT_EQ(done.size(), 1u);
  EXPECT_EQ(done[0].frame_id, 513u);
  OusterScanStats st;
  const auto scan = ouster_frame_to_scan(done[0], make_ouster_xyz_table(ouster_small_meta(OusterLidarProfile::kRng15Rfl8Nir8, 27.67)),
                                         OusterScanConfig{}, st);
  EXPECT_EQ(st.dropped_zero_range, 2u);  // row 1 of both columns
  ASSERT_EQ(scan.cloud.size(), 6u);
  // points come row by row: row 0 (m 0, m 2), row 2 (m 0, m 2), row 3 (...)
  EXPECT_EQ(scan.cloud.ring[3], 2u);
  EXPECT_NEAR(scan.cloud.xyz[3].x(), 0.0f, 1e-5f);
  EXPECT_NEAR(scan.cloud.xyz[3].y(), -3.008f, 1e-5f);
  // m = 0, θ_e = 2π: row 2 lies on +x at r
  EXPECT_NEAR(scan.cloud.xyz[2].x(), 3.0f, 1e-5f);
  EXPECT_NEAR(scan.stamp, 5.0, 1e-12);
  EXPECT_NEAR(scan.cloud.time_s[3], 0.012207031f, 1e-7f);
  EXPECT_FLOAT_EQ(scan.cloud.intensity[0], 40.0f);
}

TEST(OusterPacket, DecodesASingleReturnPacketBuiltByHand) {
  const auto fmt = OusterPacketFormat::from(ouster_small_format(OusterLidarProfile::kRng19Rfl8Sig16Nir16));
  ASSERT_EQ(fmt.packet_size(), 32u + 2u * (12u + 4u * 12u) + 32u);
  std::vector<std::uint8_t> b(fmt.packet_size(), 0);
  ouster_put<std::uint16_t>(b, 0, 1);
  ouster_put<std::uint16_t>(b, 2, 9);
  for (std::size_t c = 0; c < 2; ++c) {
    const std::size_t col = 32 + c * fmt.column_size();
    ouster_put<std::uint64_t>(b, col, 7000000000ull + 1000ull * c);
    ouster_put<std::uint16_t>(b, col + 8, static_cast<std::uint16_t>(4 + c));
    ouster_put<std::uint16_t>(b, col + 10, 1);
    for (std::size_t u = 0; u < 4; ++u) {
      const std::size_t px = col + 12 + u * 12;
      // 19-bit range [mm]; bits 19..23 are flags and must be masked
      ouster_put<std::uint32_t>(b, px, 0x00f80000u | static_cast<std::uint32_t>(300000 + 1000 * u + c));
      b[px + 4] = static_cast<std::uint8_t>(60 + u);
      ouster_put<std::uint16_t>(b, px + 6, static_cast<std::uint16_t>(900 + u));
      ouster_put<std::uint16_t>(b, px + 8, static_cast<std::uint16_t>(4000 + u));
    }
  }
  const auto p = decode_ouster_lidar_packet(b, fmt, 8, "hand.pcap", 0);
  EXPECT_EQ(p.frame_id, 9u);
  EXPECT_EQ(p.columns[1].measurement_id, 5u);
  EXPECT_EQ(p.columns[1].timestamp_ns, 7000001000ull);
  EXPECT_EQ(p.range_mm[1 * 4 + 2], 302001u);
  EXPECT_EQ(p.reflectivity[3], 63u);
  EXPECT_EQ(p.signal[1], 901u);
  EXPECT_EQ(p.near_ir[2], 4002u);
}

TEST(OusterPacket, WrongSizesAndIdsAreInputErrors) {
  const auto fmt = OusterPacketFormat::from(ouster_small_format(OusterLidarProfile::kRng15Rfl8Nir8));
  std::vector<std::uint8_t> b(fmt.packet_size() - 1, 0);
  testing::expect_input_error([&] { decode_ouster_lidar_packet(b, fmt, 8, "x.pcap", 4242); }, "x.pcap", "byte 4242",
                              "expected a 120-byte RNG15_RFL8_NIR8 lidar packet");
  b.assign(fmt.packet_size(), 0);
  ouster_put<std::uint16_t>(b, 32 + 8, 8);   // measurement id 8 of W = 8
  ouster_put<std::uint16_t>(b, 32 + 10, 1);  // valid
  testing::expect_input_error([&] { decode_ouster_lidar_packet(b, fmt, 8, "x.pcap", 100); }, "x.pcap", "byte 140",
                              "measurement id 8 outside [0, 8)");
  std::vector<std::uint8_t> imu(47, 0);
  testing::expect_input_error([&] { decode_ouster_imu_packet(imu, "x.pcap", 7); }, "x.pcap", "byte 7",
                              "48-byte");
}

// ---- pcap ---------------------------------------------------------------------------------
// A pcap in the other byte order with nanosecond stamps: one UDP datagram in two
// IPv4 fragments behind an 802.1Q tag, an ARP frame and a TCP segment.
TEST(OusterPcap, ReassemblesFragmentsBigEndianNanosecondVlan) {
  std::vector<std::uint8_t> payload(3000);
  for (std::size_t i = 0; i < payload.size(); ++i) payload[i] = static_cast<std::uint8_t>(i * 7 + 3);
  std::vector<std::uint8_t> udp(8 + payload.size());
  ouster_put_be16(udp, 0, 7502);
  ouster_put_be16(udp, 2, 7502);
  ouster_put_be16(udp, 4, static_cast<std::uint16_t>(udp.size()));
  std::copy(payload.begin(), payload.end(), udp.begin() + 8);

  auto be32 = [](std::vector<std::uint8_t>& v, std::uint32_t x) {
    for (int s = 24; s >= 0; s -= 8) v.push_back(static_cast<std::uint8_t>(x >> s));
  };
  std::vector<std::uint8_t> file;
  be32(file, 0xa1b23c4d);  // nanosecond magic, big endian
  file.insert(file.end(), {0, 2, 0, 4});
  be32(file, 0);
  be32(file, 0);
  be32(file, 65535);
  be32(file, 1);
  auto record = [&](const std::vector<std::uint8_t>& frame, std::uint32_t ns) {
    be32(file, 1650000000);
    be32(file, ns);
    be32(file, static_cast<std::uint32_t>(frame.size()));
    be32(file, static_cast<std::uint32_t>(frame.size()));
    file.insert(file.end(), frame.begin(), frame.end());
  };
  auto ip_frame = [&](std::uint8_t proto, std::size_t frag_off, bool more, const std::uint8_t* data, std::size_t n) {
    std::vector<std::uint8_t> f(14 + 4 + 20 + n, 0);
    ouster_put_be16(f, 12, 0x8100);  // VLAN
    ouster_put_be16(f, 14, 42);      // TCI
    ouster_put_be16(f, 16, 0x0800);
    std::uint8_t* ip = f.data() + 18;
    ip[0] = 0x45;
    ip[2] = static_cast<std::uint8_t>((20 + n) >> 8);
    ip[3] = static_cast<std::uint8_t>(20 + n);
    ip[4] = 0x12;  // identification
    ip[5] = 0x34;
    const std::uint16_t ff = static_cast<std::uint16_t>((more ? 0x2000 : 0) | (frag_off / 8));
    ip[6] = static_cast<std::uint8_t>(ff >> 8);
    ip[7] = static_cast<std::uint8_t>(ff);
    ip[8] = 64;
    ip[9] = proto;
    ip[12] = 10;
    ip[15] = 1;
    ip[16] = 10;
    ip[19] = 2;
    std::copy(data, data + n, f.begin() + 38);
    return f;
  };
  std::vector<std::uint8_t> arp(42, 0);
  ouster_put_be16(arp, 12, 0x0806);
  record(arp, 1);
  const std::uint8_t tcp[20] = {};
  record(ip_frame(6, 0, false, tcp, sizeof tcp), 2);
  record(ip_frame(17, 1480, false, udp.data() + 1480, udp.size() - 1480), 3);  // last fragment first
  record(ip_frame(17, 0, true, udp.data(), 1480), 500);
  const auto path = (testing::test_temp_dir() / "frag.pcap").string();
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(file.data()),
                                             static_cast<std::streamsize>(file.size()));
  PcapReader r(path);
  EXPECT_TRUE(r.nanosecond());
  PcapUdpDatagram d;
  ASSERT_TRUE(r.next(d));
  EXPECT_EQ(d.dst_port, 7502);
  EXPECT_EQ(d.src_ip, 0x0a000001u);
  EXPECT_EQ(d.payload, payload);
  EXPECT_DOUBLE_EQ(d.t, 1650000000.0 + 500e-9);
  EXPECT_FALSE(r.next(d));
  EXPECT_EQ(r.stats().records, 4u);
  EXPECT_EQ(r.stats().skipped_non_ipv4, 1u);
  EXPECT_EQ(r.stats().skipped_non_udp, 1u);
  EXPECT_EQ(r.stats().fragments, 2u);
  EXPECT_EQ(r.stats().reassembled, 1u);
  EXPECT_EQ(r.stats().incomplete_fragmented, 0u);
}

TEST(OusterPcap, TruncatedFileNamesTheByteOffset) {
  const std::string all = ouster_slurp(kOusterPcap);
  // record 0 header at 24, its 8490 data bytes, record 1 header at 24 + 16 + 8490 = 8530
  const auto path = (testing::test_temp_dir() / "cut.pcap").string();
  std::ofstream(path, std::ios::binary).write(all.data(), 8530 + 16 + 100);
  PcapReader r(path);
  PcapUdpDatagram d;
  ASSERT_TRUE(r.next(d));
  EXPECT_EQ(d.record_offset, 24u);
  testing::expect_input_error([&] { r.next(d); }, path, "byte 8530", "truncated record: expected 8490 bytes");

  const auto meta = read_ouster_metadata(kOusterMeta);
  testing::expect_input_error([&] { read_ouster_capture(path, meta, [](OusterFrame&&) {}, nullptr); }, path,
                              "byte 8530", "truncated record");
  const auto hdr = (testing::test_temp_dir() / "hdr.pcap").string();
  std::ofstream(hdr, std::ios::binary).write(all.data(), 8530 + 9);
  PcapReader r2(hdr);
  ASSERT_TRUE(r2.next(d));
  testing::expect_input_error([&] { r2.next(d); }, hdr, "byte 8530", "truncated record header");
  const auto bad = (testing::test_temp_dir() / "bad.pcap").string();
  std::ofstream(bad, std::ios::binary) << "not a capture file at all";
  testing::expect_input_error([&] { PcapReader x(bad); }, bad, "byte 0", "pcap magic");
}

TEST(OusterPcap, ReadsFromAStreamAndRejectsCorruptLengths) {
  std::string all = ouster_slurp(kOusterPcap);
  std::istringstream in(all);
  PcapReader r(in, "mem.pcap");
  PcapUdpDatagram d;
  std::size_t lidar = 0, imu = 0;
  while (r.next(d)) (d.dst_port == 7502 ? lidar : imu) += 1;
  EXPECT_EQ(lidar, 64u);
  EXPECT_EQ(imu, 10u);
  EXPECT_EQ(r.file_size(), all.size());
  // record 1's included length set to 16 MB: beyond the snap length (and the file)
  const std::uint32_t huge = 0xffffff;
  std::memcpy(all.data() + 8530 + 8, &huge, 4);
  std::istringstream bad(all);
  PcapReader r2(bad, "mem.pcap");
  ASSERT_TRUE(r2.next(d));
  testing::expect_input_error([&] { r2.next(d); }, "mem.pcap", "byte 8538",
                              "record length 16777215 exceeds the snap length 65535");
}

// ---- dataset import -------------------------------------------------------------------------
TEST(OusterImport, WritesADatasetTheReaderAccepts) {
  const auto meta = read_ouster_metadata(kOusterMeta);
  const auto dir = (testing::test_temp_dir() / "ds").string();
  const OusterImportStats st = import_ouster_capture(kOusterPcap, meta, OusterScanConfig{}, dir, DatasetInfo{});
  EXPECT_EQ(st.scans_written, 1u);
  EXPECT_EQ(st.imu_written, 10u);
  const Dataset ds = open_dataset(dir);
  EXPECT_EQ(ds.info.lidar.model, "OS-0-128");
  EXPECT_EQ(ds.info.lidar.rings, 128);
  // the sensor frame in the IMU frame: minus imu_to_sensor's translation (identity rotation)
  EXPECT_NEAR(ds.info.lidar.T_body_lidar.translation.x(), -0.006253, 1e-9);
  EXPECT_NEAR(ds.info.lidar.T_body_lidar.translation.y(), 0.011775, 1e-9);
  ASSERT_EQ(ds.num_scans(), 1u);
  const sensors::Scan s = ds.load_scan(0);
  EXPECT_EQ(s.cloud.size(), st.points.points);
  EXPECT_EQ(s.cloud.size() + st.points.dropped_zero_range, 128u * 1024u);
  EXPECT_TRUE(s.cloud.has_time());
  EXPECT_TRUE(s.cloud.has_ring());
  ASSERT_EQ(ds.imu.size(), 10u);
  EXPECT_NEAR(ds.info.imu.rate_hz, 100.0, 1.0);  // the OS-0's IMU rate, measured from its stamps
  EXPECT_NEAR(ds.imu[0].accel.norm(), 9.81, 1.0);
  EXPECT_GT(ds.imu[0].t, s.stamp);
}

}  // namespace
}  // namespace georeg::io
