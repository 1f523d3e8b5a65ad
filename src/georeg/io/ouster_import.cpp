#include "georeg/io/ouster_import.h"

#include <span>

#include <fmt/format.h>

#include "georeg/common/log.h"

namespace georeg::io {

OusterCaptureStats read_ouster_capture(const std::string& pcap_path, const OusterMetadata& meta,
                                       const std::function<void(OusterFrame&&)>& on_frame,
                                       const std::function<void(const OusterImuPacket&)>& on_imu) {
  PcapReader pcap(pcap_path);
  return read_ouster_capture(pcap, meta, on_frame, on_imu);
}

OusterCaptureStats read_ouster_capture(PcapReader& pcap, const OusterMetadata& meta,
                                       const std::function<void(OusterFrame&&)>& on_frame,
                                       const std::function<void(const OusterImuPacket&)>& on_imu) {
  const std::string& pcap_path = pcap.path();
  OusterCaptureStats s;
  s.bytes = pcap.file_size();
  const auto format = OusterPacketFormat::from(meta.format);
  OusterFrameAssembler assembler(meta.format);
  std::vector<OusterFrame> done;
  PcapUdpDatagram d;
  auto flush = [&] {
    for (auto& f : done) on_frame(std::move(f));
    done.clear();
  };
  while (pcap.next(d)) {
    if (d.dst_port == meta.udp_port_lidar) {
      ++s.lidar_packets;
      const auto p = decode_ouster_lidar_packet(std::span<const std::uint8_t>(d.payload), format,
                                                meta.format.columns_per_frame, pcap_path, d.record_offset);
      assembler.add(p, done);
      flush();
    } else if (d.dst_port == meta.udp_port_imu) {
      ++s.imu_packets;
      const auto p = decode_ouster_imu_packet(std::span<const std::uint8_t>(d.payload), pcap_path, d.record_offset);
      if (on_imu) on_imu(p);
    } else {
      ++s.other_port_datagrams;
    }
  }
  assembler.finish(done);
  flush();
  s.pcap = pcap.stats();
  s.frames = assembler.stats();
  return s;
}

OusterImportStats import_ouster_capture(const std::string& pcap_path, const OusterMetadata& meta,
                                        const OusterScanConfig& cfg, const std::string& out_dir, DatasetInfo info) {
  info.lidar.model = meta.prod_line;
  info.lidar.rings = meta.format.pixels_per_column;
  info.lidar.columns = meta.format.columns_per_frame;
  info.lidar.rate_hz = meta.rate_hz;
  info.lidar.T_body_lidar = Extrinsic::from_isometry(ouster_T_imu_sensor(meta));
  DatasetWriter writer(out_dir, info);
  const OusterXyzTable xyz = make_ouster_xyz_table(meta);
  OusterImportStats st;
  bool have_stamp = false, have_imu = false;
  double last_stamp = 0.0, last_imu = 0.0;
  auto on_frame = [&](OusterFrame&& f) {
    if (cfg.skip_incomplete_frames && !f.complete) {
      ++st.frames_skipped_incomplete;
      return;
    }
    sensors::Scan scan = ouster_frame_to_scan(f, xyz, cfg, st.points);
    if (scan.cloud.empty()) {
      ++st.frames_skipped_empty;
      return;
    }
    if (have_stamp && !(scan.stamp > last_stamp)) {
      ++st.frames_skipped_time;
      spdlog::warn("{}: frame {} starts at {:.6f} s, not after the previous scan ({:.6f} s): skipped", pcap_path,
                   f.frame_id, scan.stamp, last_stamp);
      return;
    }
    scan.index = st.scans_written++;
    writer.append_scan(scan);
    have_stamp = true;
    last_stamp = scan.stamp;
  };
  auto on_imu = [&](const OusterImuPacket& p) {
    const sensors::ImuSample s = ouster_imu_sample(p);
    if (have_imu && !(s.t > last_imu)) {
      ++st.imu_skipped_time;
      return;
    }
    writer.append_imu(s);
    ++st.imu_written;
    have_imu = true;
    last_imu = s.t;
  };
  double first_imu = 0.0;
  auto on_imu_counted = [&](const OusterImuPacket& p) {
    on_imu(p);
    if (st.imu_written == 1) first_imu = last_imu;
  };
  st.capture = read_ouster_capture(pcap_path, meta, on_frame, on_imu_counted);
  if (st.imu_written >= 2) {  // the IMU rate as sent (100 Hz on current firmware)
    info.imu.rate_hz = static_cast<double>(st.imu_written - 1) / (last_imu - first_imu);
    writer.write_info(info);
  }
  writer.close();
  return st;
}

std::string ouster_import_stats_text(const OusterImportStats& s) {
  const auto& c = s.capture;
  std::string out;
  out += fmt::format("pcap: {} bytes, {} records, {} UDP datagrams ({} reassembled from {} fragments, {} incomplete)\n",
                     c.bytes, c.pcap.records, c.pcap.udp_datagrams, c.pcap.reassembled, c.pcap.fragments,
                     c.pcap.incomplete_fragmented);
  out += fmt::format("skipped records: {} non-IPv4, {} non-UDP, {} cut by the snap length, {} on other ports\n",
                     c.pcap.skipped_non_ipv4, c.pcap.skipped_non_udp, c.pcap.skipped_truncated,
                     c.other_port_datagrams);
  out += fmt::format("packets: {} lidar, {} IMU\n", c.lidar_packets, c.imu_packets);
  out += fmt::format("frames: {} ({} complete), {} duplicate columns, {} valid columns outside the window\n",
                     c.frames.frames, c.frames.complete_frames, c.frames.duplicate_columns,
                     c.frames.out_of_window_columns);
  out += fmt::format("scans written: {} (skipped: {} incomplete, {} empty, {} time not increasing)\n",
                     s.scans_written, s.frames_skipped_incomplete, s.frames_skipped_empty, s.frames_skipped_time);
  out += fmt::format("points: {} (dropped: {} zero range = no return, {} below min_range_m)\n", s.points.points,
                     s.points.dropped_zero_range, s.points.dropped_min_range);
  out += fmt::format("IMU samples written: {} (skipped {} with time not increasing)\n", s.imu_written,
                     s.imu_skipped_time);
  return out;
}

}  // namespace georeg::io
