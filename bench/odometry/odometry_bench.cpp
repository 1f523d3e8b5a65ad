// Odometry stages on a synthetic 128 x 1024 scan (OS-0-128 1024x10 layout):
// deskew, voxel filter, registration against the keyframe map, and a whole
// LidarOdometry::process per scan of a synthetic flight.
#include <benchmark/benchmark.h>

#include <cstdint>
#include <memory>
#include <vector>

#include "georeg/odometry/deskew.h"
#include "georeg/odometry/lidar_odometry.h"
#include "georeg/odometry/local_map.h"
#include "georeg/odometry/voxel_grid.h"
#include "odometry/synthetic_world.h"

namespace {

using namespace georeg;
using namespace georeg::odometry;

struct Setup {
  test::World world = test::street_world();
  test::Motion motion;
  Eigen::Isometry3d T_bl = test::test_T_body_lidar();
  test::LidarSpec spec;
  std::vector<sensors::ImuSample> imu;
  std::vector<sensors::Scan> scans;

  explicit Setup(std::size_t n) {
    motion.v0 = Eigen::Vector3d(3.0, 0.0, 0.0);
    motion.yaw_rate = 0.2;
    spec.rings = 128;
    spec.columns = 1024;
    spec.max_range = 75.0;
    spec.noise_sigma = 0.02;
    imu = motion.imu_samples(0.0, 0.2 + 0.1 * static_cast<double>(n) + 0.5, 200.0);
    for (std::size_t k = 0; k < n; ++k)
      scans.push_back(test::simulate_scan(world, [&](double t) { return motion.pose(t); }, T_bl, 0.2 + 0.1 * k, spec,
                                          k, k));
  }
};

const Setup& setup() {
  static const Setup s(40);
  return s;
}

void BM_Deskew(benchmark::State& state) {
  const Setup& s = setup();
  const sensors::Scan& sc = s.scans[5];
  const Eigen::Matrix3d R0 = s.motion.q(sc.stamp).toRotationMatrix();
  for (auto _ : state) {
    const ScanMotion m = imu_scan_motion(s.imu, sc.stamp, sc.stamp + 0.1, R0.transpose() * s.motion.v(sc.stamp),
                                         R0.transpose() * Eigen::Vector3d(0, 0, -9.80665), Eigen::Vector3d::Zero(),
                                         Eigen::Vector3d::Zero());
    benchmark::DoNotOptimize(deskew(sc.cloud, s.T_bl, m));
  }
  state.counters["points"] = static_cast<double>(sc.cloud.size());
}
BENCHMARK(BM_Deskew)->Unit(benchmark::kMillisecond);

void BM_VoxelFilter(benchmark::State& state) {
  const Setup& s = setup();
  const double voxel = static_cast<double>(state.range(0)) / 100.0;
  std::size_t kept = 0;
  for (auto _ : state) kept = voxel_downsample(s.scans[5].cloud.xyz, voxel).size();
  state.counters["kept"] = static_cast<double>(kept);
}
BENCHMARK(BM_VoxelFilter)->Arg(10)->Arg(50)->Unit(benchmark::kMillisecond);

// Configurations compared by BM_LidarOdometryProcess/<variant>.
OdometryConfig variant_config(std::int64_t v) {
  OdometryConfig c;
  if (v == 1) c.registration.association.neighbourhood = surfel::Neighbourhood::kCells8;
  if (v == 2) c.registration.cell_sizes_m = {1.0, 0.5};  // no 2 m level
  if (v == 3) c.registration_voxel_m = 0.5;  // the first default
  if (v == 4) {
    c.registration.association.neighbourhood = surfel::Neighbourhood::kCells8;
    c.registration.cell_sizes_m = {1.0, 0.5};
  }
  return c;
}

// Whole odometry per scan: the first 10 scans warm the keyframe map up, then
// every iteration processes the next scan (wrapping around re-creates the
// odometry). Arg: 0 = defaults, 1 = cells8 association, 2 = levels 1/0.5 m,
// 3 = 0.5 m registration voxels, 4 = 1 and 2.
void BM_LidarOdometryProcess(benchmark::State& state) {
  const Setup& s = setup();
  const OdometryConfig cfg = variant_config(state.range(0));
  std::size_t k = 0;
  auto odo = std::make_unique<LidarOdometry>(cfg, s.T_bl, s.imu);
  for (; k < 10; ++k) odo->process(s.scans[k]);
  std::size_t iterations = 0;
  for (auto _ : state) {
    if (k == s.scans.size()) {
      state.PauseTiming();
      odo = std::make_unique<LidarOdometry>(cfg, s.T_bl, s.imu);
      for (k = 0; k < 10; ++k) odo->process(s.scans[k]);
      state.ResumeTiming();
    }
    const ProcessedScan p = odo->process(s.scans[k++]);
    iterations += static_cast<std::size_t>(p.odom.iterations);
    benchmark::DoNotOptimize(p.odom.T_odom_body);
  }
  state.counters["lm_iterations"] = benchmark::Counter(static_cast<double>(iterations), benchmark::Counter::kAvgIterations);
}
// Process CPU time (TBB workers included): on the shared machine wall time
// mostly measures the other jobs; CPU time per scan / 2 cores bounds the rate.
BENCHMARK(BM_LidarOdometryProcess)->DenseRange(0, 4)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();

// Adding one scan to a local map (label filter, voxel filter, surfel accumulation).
void BM_LocalMapAdd(benchmark::State& state) {
  const Setup& s = setup();
  const sensors::PointCloud body = deskew(s.scans[5].cloud, s.T_bl, ScanMotion::identity(0.0));
  LocalMapConfig c;
  c.tau_m = 0.0;
  c.max_path_length_m = 1e9;
  c.max_duration_s = 1e9;
  LocalMapBuilder b(c);
  double x = 0.0;
  for (auto _ : state) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation().x() = (x += 0.6);
    benchmark::DoNotOptimize(b.add(0, x, T, body, Eigen::Vector3d::Zero()));
  }
}
BENCHMARK(BM_LocalMapAdd)->Unit(benchmark::kMillisecond)->Iterations(30);

}  // namespace
