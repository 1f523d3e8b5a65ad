#include "georeg/geometry/alignment.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <vector>

#include "georeg/common/error.h"
#include "geometry/test_util.h"

namespace georeg::geometry {
namespace {

using V3 = Eigen::Vector3d;
using Q = Eigen::Quaterniond;
using Points = std::vector<V3>;

/// Source points spread like a flight: +-50 m horizontally, +-10 m vertically.
Points random_cloud(int n) {
  Points p;
  for (int i = 0; i < n; ++i) p.emplace_back(test::uniform(-50, 50), test::uniform(-50, 50), test::uniform(-10, 10));
  return p;
}

Points transform(const Points& src, const SE3d& T, double scale, double sigma) {
  Points dst;
  for (const V3& p : src) dst.push_back(scale * (T.q * p) + T.t + V3(test::gauss(sigma), test::gauss(sigma), test::gauss(sigma)));
  return dst;
}

/// RMS over src of the difference between the estimated and the true mapping.
double model_error(const Alignment& a, const SE3d& T, double scale, const Points& src) {
  double s = 0;
  for (const V3& p : src) s += ((a.scale * (a.T_dst_src.q * p) + a.T_dst_src.t) - (scale * (T.q * p) + T.t)).squaredNorm();
  return std::sqrt(s / src.size());
}

double rotation_error(const Alignment& a, const SE3d& T) {
  return so3::log(Q(a.T_dst_src.q.conjugate() * T.q)).norm();
}

SE3d random_yaw_pose(double yaw) {
  return SE3d(Q(Eigen::AngleAxisd(yaw, V3::UnitZ())), V3(312.0, -87.5, 4.2));
}

/// Replaces a fraction of the targets with gross outliers 50..500 m away (GNSS outliers).
std::vector<bool> add_outliers(Points& dst, double fraction) {
  std::vector<bool> outlier(dst.size(), false);
  for (std::size_t k = 0; k < dst.size(); ++k) {
    if (test::uniform(0, 1) < fraction) {
      dst[k] += test::uniform(50, 500) * test::random_unit();
      outlier[k] = true;
    }
  }
  return outlier;
}

TEST(Umeyama, ExactWithoutNoise) {
  const Points src = random_cloud(10);
  const SE3d T(test::random_quat(), test::random_vector(100));
  const Alignment a = align_umeyama(src, transform(src, T, 1.0, 0.0));
  EXPECT_LT(rotation_error(a, T), 1e-12);
  EXPECT_LT((a.T_dst_src.t - T.t).norm(), 1e-10);
  EXPECT_EQ(a.scale, 1.0);
  EXPECT_LT(a.rms_m, 1e-10);
  EXPECT_EQ(a.num_inliers, 10u);
}

TEST(Umeyama, CoplanarPointsNeedTheReflectionFix) {
  Points src;
  for (int i = 0; i < 12; ++i) src.emplace_back(test::uniform(-20, 20), test::uniform(-20, 20), 0.0);
  const SE3d T(test::random_quat(), test::random_vector(10));
  const Alignment a = align_umeyama(src, transform(src, T, 1.0, 0.0));
  EXPECT_LT(rotation_error(a, T), 1e-11);
  EXPECT_GT(a.T_dst_src.rotation_matrix().determinant(), 0.0);
}

TEST(Umeyama, WithScale) {
  const Points src = random_cloud(20);
  const SE3d T(test::random_quat(), test::random_vector(100));
  AlignmentConfig cfg;
  cfg.with_scale = true;
  const Alignment a = align_umeyama(src, transform(src, T, 1.05, 0.0), {}, cfg);
  EXPECT_NEAR(a.scale, 1.05, 1e-12);
  EXPECT_LT(rotation_error(a, T), 1e-12);
  EXPECT_LT(model_error(a, T, 1.05, src), 1e-9);
}

TEST(Umeyama, NoiseWithinPrediction) {
  const int n = 200;
  const double sigma = 0.05;
  const Points src = random_cloud(n);
  const SE3d T(test::random_quat(), test::random_vector(100));
  const Alignment a = align_umeyama(src, transform(src, T, 1.0, sigma));
  // Least squares with 6 parameters: the fitted mapping errs by sigma sqrt(6/n) RMS
  // over the points; the residual RMS is sigma sqrt(3 - 6/n).
  const double predicted = sigma * std::sqrt(6.0 / n);
  EXPECT_LT(model_error(a, T, 1.0, src), 2.5 * predicted);
  EXPECT_GT(model_error(a, T, 1.0, src), 0.2 * predicted);  // not suspiciously exact
  EXPECT_NEAR(a.rms_m, sigma * std::sqrt(3.0 - 6.0 / n), 0.2 * sigma);  // ~4 std of the sample RMS
  // Rotation: sigma / (sqrt(n) * spread), spread ~ 30 m here.
  EXPECT_LT(rotation_error(a, T), 4.0 * sigma / (std::sqrt(n) * 30.0));
}

TEST(Umeyama, ZeroWeightsIgnorePairs) {
  const Points src = random_cloud(12);
  const SE3d T(test::random_quat(), test::random_vector(20));
  Points dst = transform(src, T, 1.0, 0.0);
  std::vector<double> w(src.size(), 1.0);
  dst[3] += V3(100, 0, 0);
  dst[7] += V3(0, -300, 50);
  w[3] = w[7] = 0.0;
  const Alignment a = align_umeyama(src, dst, w);
  EXPECT_LT(model_error(a, T, 1.0, src), 1e-9);
  EXPECT_EQ(a.num_inliers, 10u);
  // Weights matter: without them the fit is off.
  EXPECT_GT(model_error(align_umeyama(src, dst), T, 1.0, src), 1.0);
}

void expect_input_error(const std::function<void()>& f, const std::string& where, const std::string& what_contains) {
  try {
    f();
    FAIL() << "expected InputError at " << where;
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), where) << e.what();
    EXPECT_NE(std::string(e.what()).find(what_contains), std::string::npos) << e.what();
  }
}

TEST(Umeyama, ClearErrors) {
  const Points src = random_cloud(5);
  const Points dst = transform(src, SE3d(), 1.0, 0.0);
  expect_input_error([&] { align_umeyama(src, Points(dst.begin(), dst.end() - 1)); }, "dst", "as many");
  expect_input_error([&] { align_umeyama(Points(src.begin(), src.begin() + 2), Points(dst.begin(), dst.begin() + 2)); },
                     "points", "at least 3");
  Points line;
  for (int i = 0; i < 6; ++i) line.push_back(V3(1, 2, 3) * i);
  expect_input_error([&] { align_umeyama(line, line); }, "src", "collinear");
  const Points same(5, V3(4, 5, 6));
  expect_input_error([&] { align_umeyama(same, dst); }, "src", "coincident");
  expect_input_error([&] { align_umeyama(src, same); }, "dst", "coincident");
  Points nan = src;
  nan[2].y() = std::nan("");
  expect_input_error([&] { align_umeyama(nan, dst); }, "pair 2", "finite");
  const std::vector<double> neg = {1, 1, -1, 1, 1};
  expect_input_error([&] { align_umeyama(src, dst, neg); }, "weight 2", ">= 0");
  const std::vector<double> short_w = {1, 1};
  expect_input_error([&] { align_umeyama(src, dst, short_w); }, "weights", "one weight per pair");
  // Error names the caller's source.
  try {
    align_umeyama(line, line, {}, {}, "refined_gnss.csv");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), "refined_gnss.csv");
  }
}

TEST(YawXY, ExactAndZHandling) {
  const Points src = random_cloud(8);
  const SE3d T = random_yaw_pose(2.9);
  const Points dst = transform(src, T, 1.0, 0.0);
  const Alignment a = align_yaw_xy(src, dst);
  EXPECT_NEAR(yaw_of(a.T_dst_src.q), 2.9, 1e-12);
  EXPECT_LT((a.T_dst_src.t - T.t).norm(), 1e-10);
  AlignmentConfig no_z;
  no_z.estimate_z = false;
  const Alignment b = align_yaw_xy(src, dst, {}, no_z);
  EXPECT_NEAR(yaw_of(b.T_dst_src.q), 2.9, 1e-12);
  EXPECT_LT((b.T_dst_src.t.head<2>() - T.t.head<2>()).norm(), 1e-10);
  EXPECT_EQ(b.T_dst_src.t.z(), 0.0);
  // Two points suffice, even at the same height.
  const Points two = {V3(0, 0, 1), V3(10, 3, 1)};
  const Alignment c = align_yaw_xy(two, transform(two, T, 1.0, 0.0));
  EXPECT_NEAR(yaw_of(c.T_dst_src.q), 2.9, 1e-12);
}

TEST(YawXY, IgnoresRollPitchOfTheTruth) {
  // Only yaw is estimated: the result is the yaw-only best fit, still a pure z rotation.
  const Points src = random_cloud(30);
  const SE3d T(Q(Eigen::AngleAxisd(0.7, V3::UnitZ()) * Eigen::AngleAxisd(0.01, V3::UnitX())), V3(1, 2, 3));
  const Alignment a = align_yaw_xy(src, transform(src, T, 1.0, 0.0));
  EXPECT_NEAR(std::abs(a.T_dst_src.q.z()), std::sin(std::acos(std::abs(a.T_dst_src.q.w()))), 1e-12);
  EXPECT_NEAR(yaw_of(a.T_dst_src.q), 0.7, 5e-3);
}

TEST(YawXY, NoiseWithinPrediction) {
  const int n = 100;
  const double sigma = 0.1;
  const Points src = random_cloud(n);
  const SE3d T = random_yaw_pose(-1.2);
  const Alignment a = align_yaw_xy(src, transform(src, T, 1.0, sigma));
  // 4 parameters (yaw, x, y, z).
  const double predicted = sigma * std::sqrt(4.0 / n);
  EXPECT_LT(model_error(a, T, 1.0, src), 2.5 * predicted);
  EXPECT_LT(std::abs(yaw_of(a.T_dst_src.q) + 1.2), 4.0 * sigma / (std::sqrt(n) * 40.0));
}

TEST(YawXY, ClearErrors) {
  const Points one = {V3(1, 2, 3)};
  expect_input_error([&] { align_yaw_xy(one, one); }, "points", "at least 2");
  const Points stacked = {V3(1, 2, 0), V3(1, 2, 10), V3(1, 2, 20)};
  expect_input_error([&] { align_yaw_xy(stacked, stacked); }, "src", "horizontally coincident");
}

TEST(RobustAlignment, RecoversFromGrossOutliers) {
  const int n = 150;
  const double sigma = 0.05;
  const Points src = random_cloud(n);
  const SE3d T(test::random_quat(), test::random_vector(100));
  Points dst = transform(src, T, 1.0, sigma);
  const std::vector<bool> outlier = add_outliers(dst, 0.35);
  Points src_in;
  for (int k = 0; k < n; ++k)
    if (!outlier[k]) src_in.push_back(src[k]);
  // Plain least squares is ruined.
  EXPECT_GT(model_error(align_umeyama(src, dst), T, 1.0, src), 1.0);
  const Alignment a = align_robust(AlignmentModel::kSE3, src, dst);
  EXPECT_EQ(a.num_inliers, src_in.size());
  EXPECT_LT(model_error(a, T, 1.0, src), 2.5 * sigma * std::sqrt(6.0 / src_in.size()));
  EXPECT_NEAR(a.rms_m, sigma * std::sqrt(3.0), 0.3 * sigma);  // ~4 std of the sample RMS
  for (int k = 0; k < n; ++k) {
    if (outlier[k]) {
      EXPECT_LT(a.weights[k], 1e-3);
    }
  }
  EXPECT_GT(a.iterations, 0);
}

TEST(RobustAlignment, YawXYWithOutliersLikeGnss) {
  const int n = 80;
  const double sigma = 0.3;  // refined GNSS noise
  const Points src = random_cloud(n);
  const SE3d T = random_yaw_pose(0.4);
  Points dst = transform(src, T, 1.0, sigma);
  const std::vector<bool> outlier = add_outliers(dst, 0.4);
  std::size_t n_in = 0;
  for (bool o : outlier) n_in += o ? 0 : 1;
  const Alignment a = align_robust(AlignmentModel::kYawXY, src, dst);
  EXPECT_EQ(a.num_inliers, n_in);
  EXPECT_LT(model_error(a, T, 1.0, src), 2.5 * sigma * std::sqrt(4.0 / n_in));
  EXPECT_LT(std::abs(yaw_of(a.T_dst_src.q) - 0.4), 4.0 * sigma / (std::sqrt(n_in) * 40.0));
}

TEST(RobustAlignment, YawXYWithoutZIgnoresAHeightOffset) {
  // GNSS ellipsoidal heights vs model normal heights: ~47 m apart, z not estimated.
  const int n = 60;
  const Points src = random_cloud(n);
  SE3d T = random_yaw_pose(-2.0);
  T.t.z() = 47.0;
  Points dst = transform(src, T, 1.0, 0.1);
  const std::vector<bool> outlier = add_outliers(dst, 0.2);
  std::size_t n_in = 0;
  for (bool o : outlier) n_in += o ? 0 : 1;
  AlignmentConfig cfg;
  cfg.estimate_z = false;
  const Alignment a = align_robust(AlignmentModel::kYawXY, src, dst, {}, cfg);
  EXPECT_EQ(a.T_dst_src.t.z(), 0.0);
  EXPECT_LT(std::abs(yaw_of(a.T_dst_src.q) + 2.0), 4.0 * 0.1 / (std::sqrt(n_in) * 40.0));
  EXPECT_LT((a.T_dst_src.t.head<2>() - T.t.head<2>()).norm(), 0.1);
  // Outliers purely vertical would not be detected horizontally; these are 3D, so most are.
  EXPECT_GE(a.num_inliers, n_in);
  EXPECT_LT(a.rms_m, 0.3);
}

TEST(RobustAlignment, MildOutliersWithoutConsensusAndHuber) {
  const int n = 100;
  const double sigma = 0.05;
  const Points src = random_cloud(n);
  const SE3d T(test::random_quat(), test::random_vector(10));
  Points dst = transform(src, T, 1.0, sigma);
  for (int k = 0; k < n; k += 10) dst[k] += V3(6, -4, 3);  // 10 % multipath-like offsets
  for (const std::string kernel : {"cauchy", "huber"}) {
    AlignmentConfig cfg;
    cfg.robust.consensus_trials = 0;
    cfg.robust.kernel = kernel;
    cfg.robust.scale_m = 0.2;
    cfg.robust.max_iterations = 200;
    const Alignment a = align_robust(AlignmentModel::kSE3, src, dst, {}, cfg);
    // Cauchy rejects the offsets; Huber keeps a bounded pull of up to c per outlier,
    // a bias of at most n_out c / n_in on top of the noise.
    const double bias = kernel == "huber" ? 10 * cfg.robust.scale_m / 90 : 0.0;
    EXPECT_LT(model_error(a, T, 1.0, src), 3.0 * sigma * std::sqrt(6.0 / 90) + bias) << kernel;
  }
  // The plain fit is visibly biased by them.
  EXPECT_GT(model_error(align_umeyama(src, dst), T, 1.0, src), 0.2);
}

TEST(RobustAlignment, DeterministicForASeed) {
  const Points src = random_cloud(60);
  Points dst = transform(src, SE3d(test::random_quat(), V3(5, 5, 5)), 1.0, 0.1);
  add_outliers(dst, 0.3);
  const Alignment a = align_robust(AlignmentModel::kSE3, src, dst);
  const Alignment b = align_robust(AlignmentModel::kSE3, src, dst);
  EXPECT_EQ(a.T_dst_src.q.coeffs(), b.T_dst_src.q.coeffs());
  EXPECT_EQ(a.T_dst_src.t, b.T_dst_src.t);
  EXPECT_EQ(a.weights, b.weights);
}

TEST(RobustAlignment, ClearErrors) {
  const Points src = random_cloud(5);
  AlignmentConfig cfg;
  cfg.robust.kernel = "tukey";
  expect_input_error([&] { align_robust(AlignmentModel::kSE3, src, src, {}, cfg); }, "field 'robust.kernel'",
                     "cauchy, huber or none");
  expect_input_error([&] { align_robust(AlignmentModel::kSE3, Points(src.begin(), src.begin() + 2),
                                        Points(src.begin(), src.begin() + 2)); },
                     "points", "at least 3");
}

}  // namespace
}  // namespace georeg::geometry
