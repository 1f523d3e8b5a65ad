// Decode rate of the Ouster capture reader on the real OS-0-128 capture
// (545 kB, 64 RNG15_RFL8_NIR8 lidar packets = 1 frame, 10 IMU packets):
// pcap -> packets -> frame, and frame -> sensors::Scan (XYZ, time, ring).
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "georeg/io/ouster_import.h"

namespace {

const std::string kOusterBenchPcap =
    std::string(GEOREG_SHARED_DATA_DIR) + "/lidar/OS-0-128-U1_v2.3.0_1024x10.pcap";
const std::string kOusterBenchMeta =
    std::string(GEOREG_SHARED_DATA_DIR) + "/lidar/OS-0-128-U1_v2.3.0_1024x10.json";

// pcap + packet decoding + frame assembly: MB/s of capture file.
void BM_OusterDecodeCapture(benchmark::State& st) {
  const auto meta = georeg::io::read_ouster_metadata(kOusterBenchMeta);
  std::uint64_t bytes = 0;
  for (auto _ : st) {
    std::size_t frames = 0;
    const auto s = georeg::io::read_ouster_capture(
        kOusterBenchPcap, meta, [&](georeg::io::OusterFrame&& f) { frames += f.columns_received; }, nullptr);
    bytes += s.bytes;
    benchmark::DoNotOptimize(frames);
  }
  st.SetBytesProcessed(static_cast<std::int64_t>(bytes));
}
BENCHMARK(BM_OusterDecodeCapture)->Unit(benchmark::kMillisecond);

// Everything up to the scans: decoding as above plus XYZ / time / ring per point.
void BM_OusterCaptureToScans(benchmark::State& st) {
  const auto meta = georeg::io::read_ouster_metadata(kOusterBenchMeta);
  const auto xyz = georeg::io::make_ouster_xyz_table(meta);
  std::uint64_t bytes = 0;
  std::size_t points = 0;
  for (auto _ : st) {
    georeg::io::OusterScanStats ss;
    const auto s = georeg::io::read_ouster_capture(
        kOusterBenchPcap, meta,
        [&](georeg::io::OusterFrame&& f) {
          const auto scan = georeg::io::ouster_frame_to_scan(f, xyz, georeg::io::OusterScanConfig{}, ss);
          benchmark::DoNotOptimize(scan.cloud.xyz.data());
        },
        nullptr);
    bytes += s.bytes;
    points += ss.points;
  }
  st.SetBytesProcessed(static_cast<std::int64_t>(bytes));
  st.SetItemsProcessed(static_cast<std::int64_t>(points));
}
BENCHMARK(BM_OusterCaptureToScans)->Unit(benchmark::kMillisecond);

}  // namespace
