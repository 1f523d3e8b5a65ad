// libFuzzer target: an Ouster capture read from arbitrary pcap bytes (pcap
// records, Ethernet/VLAN/IPv4 fragments/UDP, lidar and IMU packets, frame
// assembly, XYZ). The first input byte picks the lidar profile; the metadata
// is a small synthetic sensor (16 beams, 4 columns per packet, 64 columns) so
// that short inputs can hold whole packets. The only accepted failure is
// georeg::InputError.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "georeg/common/error.h"
#include "georeg/common/log.h"
#include "georeg/io/ouster_import.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  georeg::set_log_level("off");
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  using namespace georeg::io;
  OusterMetadata m;
  m.format.pixels_per_column = 16;
  m.format.columns_per_packet = 4;
  m.format.columns_per_frame = 64;
  m.format.column_window_first = (data[0] >> 1) & 63;  // also windows that wrap through 0 (bits 1-6)
  m.format.column_window_last = 40;
  m.format.pixel_shift_by_row.assign(16, 0);
  m.format.udp_profile_lidar = (data[0] & 1)    ? OusterLidarProfile::kLegacy
                               : (data[0] & 128) ? OusterLidarProfile::kRng19Rfl8Sig16Nir16
                                                 : OusterLidarProfile::kRng15Rfl8Nir8;
  for (int u = 0; u < 16; ++u) {
    m.beam_altitude_angles_deg.push_back(45.0 - 6.0 * u);
    m.beam_azimuth_angles_deg.push_back(u % 2 ? 3.0 : -3.0);
  }
  m.lidar_origin_to_beam_origin_mm = 27.67;
  m.lidar_mode = "64x10";
  m.rate_hz = 10.0;
  std::istringstream in(std::string(reinterpret_cast<const char*>(data) + 1, size - 1));
  try {
    PcapReader pcap(in, "fuzz.pcap");
    const OusterXyzTable xyz = make_ouster_xyz_table(m);
    OusterScanStats st;
    read_ouster_capture(
        pcap, m, [&](OusterFrame&& f) { ouster_frame_to_scan(f, xyz, OusterScanConfig{}, st); },
        [](const OusterImuPacket& p) { ouster_imu_sample(p); });
  } catch (const georeg::InputError&) {
  }
  return 0;
}
