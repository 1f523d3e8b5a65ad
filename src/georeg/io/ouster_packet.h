#pragma once
// Ouster lidar and IMU UDP packets, and frames assembled from them.
//
// Lidar packet layouts (little endian; H = pixels_per_column, C = columns_per_packet):
//   LEGACY:          C × [column header 16 B: timestamp u64 ns, measurement_id u16,
//                          frame_id u16, encoder_count u32;
//                         H × 12-byte pixel: range u32 (low 20 bits, mm),
//                          reflectivity u16, signal u16, near_ir u16, unused u16;
//                         status u32 (0xffffffff = valid column)]
//   RNG15_RFL8_NIR8: packet header 32 B (packet_type u16, frame_id u16, init_id u24,
//                      serial u40, ...); C × [column header 12 B: timestamp u64 ns,
//                      measurement_id u16, status u16 (bit 0 = valid);
//                      H × 4-byte pixel: range low 15 bits in units of 8 mm,
//                      reflectivity u8 at byte 2, near_ir u8 at byte 3 (×16 = NIR
//                      counts of the other profiles)]; packet footer 32 B.
//   RNG19_RFL8_SIG16_NIR16: headers and footer as RNG15_RFL8_NIR8; 12-byte pixel:
//                      range low 19 bits of u32 [mm], reflectivity u8 at byte 4,
//                      signal u16 at byte 6, near_ir u16 at byte 8.
// IMU packet (LEGACY IMU profile, 48 B): diagnostic, accelerometer and gyroscope
//   timestamps u64 ns, acceleration xyz f32 [g], angular rate xyz f32 [deg/s].
//
// A frame is one revolution: the columns of the packets that share a frame id,
// stored staggered (column index = measurement id, as the sensor sends them).
#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "georeg/io/ouster_metadata.h"

namespace georeg::io {

/// Byte sizes of a lidar packet of one profile.
struct OusterPacketFormat {
  OusterLidarProfile profile = OusterLidarProfile::kLegacy;
  std::size_t pixels_per_column = 0, columns_per_packet = 0;
  std::size_t packet_header = 0, column_header = 0, pixel = 0, column_footer = 0, packet_footer = 0;
  std::size_t column_size() const { return column_header + pixels_per_column * pixel + column_footer; }
  std::size_t packet_size() const { return packet_header + columns_per_packet * column_size() + packet_footer; }
  static OusterPacketFormat from(const OusterDataFormat& f);
};

/// One decoded column (all H pixels of one measurement id).
struct OusterColumn {
  std::uint64_t timestamp_ns = 0;
  std::uint16_t measurement_id = 0;
  std::uint32_t frame_id = 0;
  std::uint32_t encoder_count = 0;  ///< LEGACY only (0 otherwise)
  std::uint32_t status = 0;         ///< raw status word
  bool valid = false;               ///< the sensor marked the column as measured
};

/// One decoded lidar packet. Pixel (column c, row u) is at index c·H + u.
struct OusterLidarPacket {
  std::uint16_t packet_type = 0;  ///< 1 for lidar data (RNG15 / RNG19 profiles), 0 for LEGACY (has none)
  std::uint32_t frame_id = 0;
  std::vector<OusterColumn> columns;
  std::vector<std::uint32_t> range_mm;
  std::vector<std::uint16_t> reflectivity, signal, near_ir;  ///< signal stays 0 in RNG15_RFL8_NIR8
};

/// Decodes a lidar UDP payload. Throws InputError(source, byte `offset`) when
/// its size differs from the profile's or a measurement id or frame id is out of range.
OusterLidarPacket decode_ouster_lidar_packet(std::span<const std::uint8_t> buf, const OusterPacketFormat& format,
                                             int columns_per_frame, const std::string& source, std::uint64_t offset);

struct OusterImuPacket {
  std::uint64_t diagnostic_ts_ns = 0, accel_ts_ns = 0, gyro_ts_ns = 0;
  Eigen::Vector3f accel_g = Eigen::Vector3f::Zero();      ///< [g]
  Eigen::Vector3f gyro_deg_s = Eigen::Vector3f::Zero();   ///< [deg/s]
};
inline constexpr std::size_t kOusterImuPacketSize = 48;
/// Decodes a LEGACY IMU UDP payload (InputError on a wrong size or a non-finite value).
OusterImuPacket decode_ouster_imu_packet(std::span<const std::uint8_t> buf, const std::string& source,
                                         std::uint64_t offset);

/// One revolution, H × W row-major images (index u·W + m), staggered.
struct OusterFrame {
  std::uint32_t frame_id = 0;
  int rows = 0, cols = 0;
  std::vector<std::uint64_t> timestamp_ns;  ///< per column (0 when not received)
  std::vector<std::uint32_t> status;        ///< per column
  std::vector<std::uint8_t> received;       ///< per column: a packet carried it, marked valid
  std::vector<std::uint32_t> range_mm;
  std::vector<std::uint16_t> reflectivity, signal, near_ir;
  std::size_t columns_received = 0;
  std::size_t packets = 0;
  bool complete = false;  ///< every column of the column window was received

  OusterFrame() = default;
  OusterFrame(std::uint32_t id, int h, int w);
};

struct OusterFrameStats {
  std::size_t packets = 0;
  std::size_t frames = 0;            ///< frames emitted (complete or not)
  std::size_t complete_frames = 0;
  std::size_t duplicate_columns = 0;  ///< a measurement id seen twice in one frame (later one kept)
  std::size_t out_of_window_columns = 0;  ///< valid columns outside column_window (ignored)
};

/// Groups packets into frames by frame id: a frame ends when a packet of
/// another frame id arrives (or at finish()).
class OusterFrameAssembler {
 public:
  explicit OusterFrameAssembler(const OusterDataFormat& format);
  /// Adds a packet; appends the frame it closed (if any) to `done`.
  void add(const OusterLidarPacket& packet, std::vector<OusterFrame>& done);
  /// Closes the current frame (appends it to `done` if it has any column).
  void finish(std::vector<OusterFrame>& done);
  const OusterFrameStats& stats() const { return stats_; }

 private:
  void close(std::vector<OusterFrame>& done);
  OusterDataFormat format_;
  OusterFrame current_;
  std::vector<std::size_t> take_;  ///< scratch: packet columns kept by add()
  bool open_ = false;
  OusterFrameStats stats_;
};

}  // namespace georeg::io
