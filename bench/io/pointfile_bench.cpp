// Throughput of the point-file readers/writers (PLY scans, the real VLP-16
// PCD, LAS) and the memory of streaming a 10^7-point LAS file.
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "georeg/io/las.h"
#include "georeg/io/pcd.h"
#include "georeg/io/ply.h"

namespace {

using namespace georeg;

double peak_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // Linux: kilobytes
}

sensors::PointCloud make_scan(std::size_t n) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> u(-80.f, 80.f);
  sensors::PointCloud c;
  for (std::size_t i = 0; i < n; ++i) {
    c.xyz.emplace_back(u(rng), u(rng), u(rng));
    c.time_s.push_back(0.1f * static_cast<float>(i) / static_cast<float>(n));
    c.ring.push_back(static_cast<std::uint16_t>(i % 128));
    c.label.push_back(static_cast<std::uint8_t>(i % 7));
  }
  return c;
}

// One OS-0-128 scan in 1024x10 mode: 131072 points.
void BM_PlyScanWrite(benchmark::State& st) {
  const auto c = make_scan(static_cast<std::size_t>(st.range(0)));
  for (auto _ : st) {
    std::ostringstream out;
    io::write_scan_ply(out, c);
    benchmark::DoNotOptimize(out.str().size());
  }
  st.SetItemsProcessed(st.iterations() * st.range(0));
}
BENCHMARK(BM_PlyScanWrite)->Arg(131072)->Unit(benchmark::kMillisecond);

void BM_PlyScanRead(benchmark::State& st) {
  std::ostringstream out;
  io::write_scan_ply(out, make_scan(static_cast<std::size_t>(st.range(0))));
  const std::string bytes = out.str();
  for (auto _ : st) {
    std::istringstream in(bytes);
    benchmark::DoNotOptimize(io::read_scan_ply(in, "bench.ply").size());
  }
  st.SetItemsProcessed(st.iterations() * st.range(0));
  st.SetBytesProcessed(st.iterations() * static_cast<std::int64_t>(bytes.size()));
}
BENCHMARK(BM_PlyScanRead)->Arg(131072)->Unit(benchmark::kMillisecond);

void BM_PcdReadVlp16(benchmark::State& st) {
  const std::string path = std::string(GEOREG_SHARED_DATA_DIR) + "/lidar/vlp16_1673400472138016708.pcd";
  for (auto _ : st) benchmark::DoNotOptimize(io::read_pcd_cloud(path).size());
  st.SetItemsProcessed(st.iterations() * 14831);
}
BENCHMARK(BM_PcdReadVlp16)->Unit(benchmark::kMillisecond);

void BM_PcdReadCompressedVlp16(benchmark::State& st) {
  const std::string path = std::string(GEOREG_SHARED_DATA_DIR) + "/lidar/vlp16_1673400472138016708.pcd";
  std::ostringstream out;
  io::write_pcd(out, io::read_pcd(path).table, io::PcdEncoding::kBinaryCompressed);
  const std::string bytes = out.str();
  for (auto _ : st) {
    std::istringstream in(bytes);
    benchmark::DoNotOptimize(io::read_pcd(in, "c.pcd").table.rows());
  }
  st.SetItemsProcessed(st.iterations() * 14831);
}
BENCHMARK(BM_PcdReadCompressedVlp16)->Unit(benchmark::kMillisecond);

io::LasPoints make_las(std::size_t n) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(0.0, 1000.0);
  io::LasPoints p;
  for (std::size_t i = 0; i < n; ++i) {
    p.xyz.emplace_back(356000.0 + u(rng), 5655000.0 + u(rng), 40.0 + 0.05 * u(rng));
    p.classification.push_back(static_cast<std::uint8_t>(i % 7));
    p.gps_time.push_back(static_cast<double>(i) * 1e-5);
  }
  return p;
}

void BM_LasWrite(benchmark::State& st) {
  const auto p = make_las(static_cast<std::size_t>(st.range(0)));
  for (auto _ : st) {
    std::ostringstream out;
    io::write_las(out, p);
    benchmark::DoNotOptimize(out.str().size());
  }
  st.SetItemsProcessed(st.iterations() * st.range(0));
}
BENCHMARK(BM_LasWrite)->Arg(1000000)->Unit(benchmark::kMillisecond);

/// A LAS 1.4 file of `copies` × 10^6 points (one written block, repeated, count patched).
std::string big_las_file(int copies) {
  const auto path = (std::filesystem::temp_directory_path() / ("georeg_bench_" + std::to_string(copies) + "M.las"))
                        .string();
  if (std::filesystem::exists(path)) return path;
  std::ostringstream out;
  io::write_las(out, make_las(1000000));
  std::string s = out.str();
  std::uint32_t data_at;
  std::memcpy(&data_at, s.data() + 96, 4);
  const std::uint64_t n = 1000000ull * static_cast<std::uint64_t>(copies);
  std::memcpy(s.data() + 247, &n, 8);
  std::memcpy(s.data() + 255, &n, 8);  // all first returns
  std::ofstream f(path, std::ios::binary);
  f.write(s.data(), static_cast<std::streamsize>(s.size()));
  for (int k = 1; k < copies; ++k) f.write(s.data() + data_at, static_cast<std::streamsize>(s.size() - data_at));
  return path;
}

void BM_LasStreamRead10M(benchmark::State& st) {
  const std::string path = big_las_file(10);
  const double rss_before = peak_rss_mb();
  for (auto _ : st) {
    io::LasReader reader(path);
    io::LasPoints chunk;
    std::size_t n = 0;
    while (const std::size_t k = reader.read(chunk, 1 << 16)) n += k;
    benchmark::DoNotOptimize(n);
  }
  st.counters["peak_rss_MB"] = peak_rss_mb();
  st.counters["rss_growth_MB"] = peak_rss_mb() - rss_before;
  st.SetItemsProcessed(st.iterations() * 10000000);
}
BENCHMARK(BM_LasStreamRead10M)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_LasReadCloud10M(benchmark::State& st) {
  const std::string path = big_las_file(10);
  const double rss_before = peak_rss_mb();
  for (auto _ : st) benchmark::DoNotOptimize(io::read_las_cloud(path, Eigen::Vector3d(356000, 5655000, 0)).size());
  st.counters["peak_rss_MB"] = peak_rss_mb();
  st.counters["rss_growth_MB"] = peak_rss_mb() - rss_before;
  st.SetItemsProcessed(st.iterations() * 10000000);
}
BENCHMARK(BM_LasReadCloud10M)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
