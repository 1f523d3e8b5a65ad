#include "georeg/io/ouster_packet.h"

#include <cmath>
#include <cstring>

#include "georeg/common/error.h"

namespace georeg::io {
namespace {

template <class T>
T ouster_le(const std::uint8_t* p) {
  T v{};
  std::memcpy(&v, p, sizeof v);  // the packets are little endian, as is every target we build for
  return v;
}

constexpr std::uint32_t kLegacyRangeMask = 0x000fffff;  // 20 bits [mm]
constexpr std::uint32_t kLowDataRangeMask = 0x7fff;     // 15 bits
constexpr std::uint32_t kLowDataRangeUnitMm = 8;        // RNG15: range in units of 8 mm
constexpr std::uint32_t kSingleRangeMask = 0x0007ffff;  // RNG19: 19 bits [mm]
constexpr std::uint16_t kLowDataNirScale = 16;          // NIR8 → the 16-bit NIR scale of the other profiles
constexpr std::uint32_t kColumnValidBit = 0x1;

}  // namespace

OusterPacketFormat OusterPacketFormat::from(const OusterDataFormat& f) {
  OusterPacketFormat p;
  p.profile = f.udp_profile_lidar;
  p.pixels_per_column = static_cast<std::size_t>(f.pixels_per_column);
  p.columns_per_packet = static_cast<std::size_t>(f.columns_per_packet);
  if (p.profile == OusterLidarProfile::kLegacy) {
    p.packet_header = 0;
    p.column_header = 16;
    p.pixel = 12;
    p.column_footer = 4;
    p.packet_footer = 0;
  } else {
    p.packet_header = 32;
    p.column_header = 12;
    p.pixel = p.profile == OusterLidarProfile::kRng19Rfl8Sig16Nir16 ? 12 : 4;
    p.column_footer = 0;
    p.packet_footer = 32;
  }
  return p;
}

OusterLidarPacket decode_ouster_lidar_packet(std::span<const std::uint8_t> buf, const OusterPacketFormat& f,
                                             int columns_per_frame, const std::string& source,
                                             std::uint64_t offset) {
  if (buf.size() != f.packet_size())
    throw InputError(source, InputError::byte(offset),
                     "expected a " + std::to_string(f.packet_size()) + "-byte " + ouster_profile_name(f.profile) +
                         " lidar packet (" + std::to_string(f.columns_per_packet) + " columns x " +
                         std::to_string(f.pixels_per_column) + " pixels), got " + std::to_string(buf.size()) +
                         " bytes");
  const std::size_t H = f.pixels_per_column, C = f.columns_per_packet;
  const bool legacy = f.profile == OusterLidarProfile::kLegacy;
  const bool single = f.profile == OusterLidarProfile::kRng19Rfl8Sig16Nir16;
  OusterLidarPacket p;
  const std::uint8_t* b = buf.data();
  if (!legacy) {
    p.packet_type = ouster_le<std::uint16_t>(b);
    p.frame_id = ouster_le<std::uint16_t>(b + 2);
  }
  p.columns.resize(C);
  p.range_mm.resize(C * H);
  p.reflectivity.resize(C * H);
  p.signal.assign(C * H, 0);
  p.near_ir.resize(C * H);
  for (std::size_t c = 0; c < C; ++c) {
    const std::uint8_t* col = b + f.packet_header + c * f.column_size();
    OusterColumn& h = p.columns[c];
    h.timestamp_ns = ouster_le<std::uint64_t>(col);
    h.measurement_id = ouster_le<std::uint16_t>(col + 8);
    if (legacy) {
      h.frame_id = ouster_le<std::uint16_t>(col + 10);
      h.encoder_count = ouster_le<std::uint32_t>(col + 12);
      h.status = ouster_le<std::uint32_t>(col + f.column_header + H * f.pixel);
      if (c == 0) p.frame_id = h.frame_id;
    } else {
      h.frame_id = p.frame_id;
      h.status = ouster_le<std::uint16_t>(col + 10);
    }
    h.valid = (h.status & kColumnValidBit) != 0;
    if (h.valid && h.measurement_id >= columns_per_frame)
      throw InputError(source, InputError::byte(offset + f.packet_header + c * f.column_size() + 8),
                       "measurement id " + std::to_string(h.measurement_id) + " outside [0, " +
                           std::to_string(columns_per_frame) + ") (columns_per_frame)");
    const std::uint8_t* px = col + f.column_header;
    for (std::size_t u = 0; u < H; ++u, px += f.pixel) {
      const std::size_t i = c * H + u;
      if (legacy) {
        p.range_mm[i] = ouster_le<std::uint32_t>(px) & kLegacyRangeMask;
        p.reflectivity[i] = ouster_le<std::uint16_t>(px + 4);
        p.signal[i] = ouster_le<std::uint16_t>(px + 6);
        p.near_ir[i] = ouster_le<std::uint16_t>(px + 8);
      } else if (single) {
        p.range_mm[i] = ouster_le<std::uint32_t>(px) & kSingleRangeMask;
        p.reflectivity[i] = px[4];
        p.signal[i] = ouster_le<std::uint16_t>(px + 6);
        p.near_ir[i] = ouster_le<std::uint16_t>(px + 8);
      } else {
        p.range_mm[i] = (ouster_le<std::uint32_t>(px) & kLowDataRangeMask) * kLowDataRangeUnitMm;
        p.reflectivity[i] = px[2];
        p.near_ir[i] = static_cast<std::uint16_t>(px[3] * kLowDataNirScale);
      }
    }
  }
  return p;
}

OusterImuPacket decode_ouster_imu_packet(std::span<const std::uint8_t> buf, const std::string& source,
                                         std::uint64_t offset) {
  if (buf.size() != kOusterImuPacketSize)
    throw InputError(source, InputError::byte(offset),
                     "expected a 48-byte LEGACY IMU packet, got " + std::to_string(buf.size()) + " bytes");
  const std::uint8_t* b = buf.data();
  OusterImuPacket p;
  p.diagnostic_ts_ns = ouster_le<std::uint64_t>(b);
  p.accel_ts_ns = ouster_le<std::uint64_t>(b + 8);
  p.gyro_ts_ns = ouster_le<std::uint64_t>(b + 16);
  for (int k = 0; k < 3; ++k) {
    p.accel_g[k] = ouster_le<float>(b + 24 + 4 * k);
    p.gyro_deg_s[k] = ouster_le<float>(b + 36 + 4 * k);
  }
  if (!p.accel_g.allFinite() || !p.gyro_deg_s.allFinite())
    throw InputError(source, InputError::byte(offset + 24), "expected finite IMU acceleration and angular rate");
  return p;
}

OusterFrame::OusterFrame(std::uint32_t id, int h, int w) : frame_id(id), rows(h), cols(w) {
  const auto W = static_cast<std::size_t>(w), N = static_cast<std::size_t>(h) * W;
  timestamp_ns.assign(W, 0);
  status.assign(W, 0);
  received.assign(W, 0);
  range_mm.assign(N, 0);
  reflectivity.assign(N, 0);
  signal.assign(N, 0);
  near_ir.assign(N, 0);
}

OusterFrameAssembler::OusterFrameAssembler(const OusterDataFormat& format) : format_(format) {}

void OusterFrameAssembler::close(std::vector<OusterFrame>& done) {
  if (!open_) return;
  open_ = false;
  if (current_.columns_received == 0) return;
  std::size_t in_window = 0;
  for (int m = 0; m < current_.cols; ++m)
    if (current_.received[static_cast<std::size_t>(m)] && format_.in_window(m)) ++in_window;
  current_.complete = static_cast<int>(in_window) == format_.window_columns();
  ++stats_.frames;
  if (current_.complete) ++stats_.complete_frames;
  done.push_back(std::move(current_));
}

void OusterFrameAssembler::add(const OusterLidarPacket& p, std::vector<OusterFrame>& done) {
  ++stats_.packets;
  if (open_ && p.frame_id != current_.frame_id) close(done);
  if (!open_) {
    current_ = OusterFrame(p.frame_id, format_.pixels_per_column, format_.columns_per_frame);
    open_ = true;
  }
  ++current_.packets;
  const auto H = static_cast<std::size_t>(current_.rows), W = static_cast<std::size_t>(current_.cols);
  std::vector<std::size_t>& take = take_;  // packet column -> measurement id, for the columns kept
  take.clear();
  for (std::size_t c = 0; c < p.columns.size(); ++c) {
    const OusterColumn& col = p.columns[c];
    if (!col.valid) continue;  // the sensor sends zero-filled invalid columns outside the window
    const std::size_t m = col.measurement_id;
    if (!format_.in_window(static_cast<int>(m))) {
      ++stats_.out_of_window_columns;
      continue;
    }
    if (current_.received[m]) ++stats_.duplicate_columns;
    else ++current_.columns_received;
    current_.received[m] = 1;
    current_.timestamp_ns[m] = col.timestamp_ns;
    current_.status[m] = col.status;
    take.push_back(c);
  }
  // Row by row: the packet's columns are adjacent measurement ids, so each row
  // of the frame images is written as one short contiguous run.
  for (std::size_t u = 0; u < H; ++u) {
    for (std::size_t c : take) {
      const std::size_t src = c * H + u, dst = u * W + p.columns[c].measurement_id;
      current_.range_mm[dst] = p.range_mm[src];
      current_.reflectivity[dst] = p.reflectivity[src];
      current_.signal[dst] = p.signal[src];
      current_.near_ir[dst] = p.near_ir[src];
    }
  }
}

void OusterFrameAssembler::finish(std::vector<OusterFrame>& done) { close(done); }

}  // namespace georeg::io
