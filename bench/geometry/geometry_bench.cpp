// Geometry micro-benchmarks: SO(3) exp/log, spline evaluation (double, with
// Jacobians, templated with Ceres Jets), spline fit and robust alignment.
#include <benchmark/benchmark.h>
#include <ceres/jet.h>

#include <random>
#include <vector>

#include "georeg/geometry/alignment.h"
#include "georeg/geometry/b_spline.h"

namespace georeg::geometry {
namespace {

std::vector<Eigen::Vector3d> random_rotvecs(std::size_t n) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  std::vector<Eigen::Vector3d> v(n);
  for (auto& x : v) x = Eigen::Vector3d(u(rng), u(rng), u(rng));
  return v;
}

CubicBSpline random_spline(std::size_t n) {
  const auto rv = random_rotvecs(n);
  std::vector<SE3d> knots(n);
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < n; ++k) {
    q = q * so3::exp(Eigen::Vector3d(0.1 * rv[k]));
    p += rv[k];
    knots[k] = SE3d(q, p);
  }
  return CubicBSpline(0.0, 0.1, knots);
}

std::vector<double> random_times(const CubicBSpline& s, std::size_t n) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(s.t_min(), s.t_max());
  std::vector<double> t(n);
  for (auto& x : t) x = u(rng);
  return t;
}

void BM_So3Exp(benchmark::State& state) {
  const auto v = random_rotvecs(1024);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(so3::exp(v[i++ & 1023]));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_So3Exp);

void BM_So3Log(benchmark::State& state) {
  std::vector<Eigen::Quaterniond> q;
  for (const auto& x : random_rotvecs(1024)) q.push_back(so3::exp(x));
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(so3::log(q[i++ & 1023]));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_So3Log);

void BM_SplinePose(benchmark::State& state) {
  const CubicBSpline s = random_spline(1000);
  const auto t = random_times(s, 1024);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(s.pose(t[i++ & 1023]));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_SplinePose);

void BM_SplinePoseWithJacobians(benchmark::State& state) {
  const CubicBSpline s = random_spline(1000);
  const auto t = random_times(s, 1024);
  std::size_t i = 0;
  PoseJacobian J;
  for (auto _ : state) {
    benchmark::DoNotOptimize(s.pose(t[i++ & 1023], &J));
    benchmark::DoNotOptimize(J);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_SplinePoseWithJacobians);

void BM_SplineAngularVelocityWithJacobians(benchmark::State& state) {
  const CubicBSpline s = random_spline(1000);
  const auto t = random_times(s, 1024);
  std::size_t i = 0;
  RotationJacobian J;
  for (auto _ : state) {
    benchmark::DoNotOptimize(s.angular_velocity_body(t[i++ & 1023], &J));
    benchmark::DoNotOptimize(J);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_SplineAngularVelocityWithJacobians);

// Templated pose with Jets over one knot's 7 parameters (what an AutoDiff cost
// functor on a single knot block pays; 4 blocks of 7 = 28 derivatives).
void BM_SplinePoseJet28(benchmark::State& state) {
  using J = ceres::Jet<double, 28>;
  const CubicBSpline s = random_spline(16);
  J data[4][7];
  for (int j = 0; j < 4; ++j)
    for (int c = 0; c < 7; ++c) data[j][c] = J(s.knot_data(5 + j)[c], 7 * j + c);
  const J* const knots[4] = {data[0], data[1], data[2], data[3]};
  double u = 0.0;
  for (auto _ : state) {
    u = u > 0.99 ? 0.0 : u + 0.013;
    benchmark::DoNotOptimize(spline_pose(knots, J(u)));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_SplinePoseJet28);

void BM_SplineFit(benchmark::State& state) {
  // 60 s of 200 Hz samples, dt = 0.1 s -> 603 knots.
  std::vector<PoseSample> samples;
  for (int i = 0; i <= 12000; ++i) {
    const double t = i * 0.005;
    samples.push_back({t, SE3d(so3::exp(Eigen::Vector3d(0.1 * std::sin(t), 0.05 * std::cos(0.7 * t), 0.3 * t)),
                               Eigen::Vector3d(20 * std::cos(0.25 * t), 20 * std::sin(0.25 * t), 0.5 * t))});
  }
  for (auto _ : state) {
    benchmark::DoNotOptimize(fit_spline(samples));
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(samples.size()));
}
BENCHMARK(BM_SplineFit)->Unit(benchmark::kMillisecond);

void BM_RobustYawXY(benchmark::State& state) {
  // 200 refined-GNSS-like pairs, 30 % gross outliers.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-100, 100), o(0, 1);
  std::normal_distribution<double> n(0, 0.2);
  std::vector<Eigen::Vector3d> src, dst;
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.8, Eigen::Vector3d::UnitZ()));
  for (int i = 0; i < 200; ++i) {
    src.emplace_back(u(rng), u(rng), 0.1 * u(rng));
    Eigen::Vector3d d = q * src.back() + Eigen::Vector3d(30, -40, 2) + Eigen::Vector3d(n(rng), n(rng), n(rng));
    if (o(rng) < 0.3) d += Eigen::Vector3d(3 * u(rng), 3 * u(rng), u(rng));
    dst.push_back(d);
  }
  for (auto _ : state) {
    benchmark::DoNotOptimize(align_robust(AlignmentModel::kYawXY, src, dst));
  }
}
BENCHMARK(BM_RobustYawXY)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace georeg::geometry

BENCHMARK_MAIN();
