#pragma once
// An Ouster capture (pcap + metadata JSON) read as frames and IMU packets, and
// written as a dataset folder (io/dataset.h) by `georeg import-ouster`.
//
// Packets on udp_port_lidar are lidar packets of the metadata's profile, those
// on udp_port_imu LEGACY IMU packets; datagrams on other ports are counted and
// skipped. Times are the sensor's timestamps (its clock: internal oscillator,
// PTP or sync pulse, whatever it was set to), in seconds.
#include <cstddef>
#include <functional>
#include <string>

#include "georeg/io/dataset.h"
#include "georeg/io/ouster_metadata.h"
#include "georeg/io/ouster_packet.h"
#include "georeg/io/ouster_scan.h"
#include "georeg/io/pcap.h"

namespace georeg::io {

struct OusterCaptureStats {
  PcapStats pcap;
  std::size_t lidar_packets = 0;
  std::size_t imu_packets = 0;
  std::size_t other_port_datagrams = 0;  ///< UDP on neither port (skipped)
  OusterFrameStats frames;
  std::uint64_t bytes = 0;  ///< size of the pcap file
};

/// Streams a capture: every assembled frame goes to on_frame (in capture
/// order), every IMU packet to on_imu (may be empty). Throws InputError for a
/// malformed file or packet (naming the pcap and the byte offset).
OusterCaptureStats read_ouster_capture(const std::string& pcap_path, const OusterMetadata& meta,
                                       const std::function<void(OusterFrame&&)>& on_frame,
                                       const std::function<void(const OusterImuPacket&)>& on_imu);
/// The same from an opened pcap reader (e.g. on a stream).
OusterCaptureStats read_ouster_capture(PcapReader& pcap, const OusterMetadata& meta,
                                       const std::function<void(OusterFrame&&)>& on_frame,
                                       const std::function<void(const OusterImuPacket&)>& on_imu);

struct OusterImportStats {
  OusterCaptureStats capture;
  OusterScanStats points;
  std::size_t scans_written = 0;
  std::size_t frames_skipped_incomplete = 0;
  std::size_t frames_skipped_time = 0;   ///< stamp not after the previous scan's (time going backwards)
  std::size_t frames_skipped_empty = 0;  ///< no point left
  std::size_t imu_written = 0;
  std::size_t imu_skipped_time = 0;      ///< IMU time not after the previous sample's
};

/// Decodes the capture and writes `out_dir` as a dataset: scans/*.ply in the
/// sensor frame (time, ring, intensity per point), scans.csv, imu.csv (IMU
/// frame = body) and dataset.yaml with lidar.T_body_lidar = the sensor frame in
/// the IMU frame. `info` supplies crs/origin/description; its lidar section
/// is filled from the metadata.
OusterImportStats import_ouster_capture(const std::string& pcap_path, const OusterMetadata& meta,
                                        const OusterScanConfig& cfg, const std::string& out_dir, DatasetInfo info);

/// The counts of an import as printable lines ("packets: ...\n...").
std::string ouster_import_stats_text(const OusterImportStats& s);

}  // namespace georeg::io
