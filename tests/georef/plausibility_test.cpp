#include "georeg/georef/plausibility.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using georeg::georef::PlausibilityConfig;
using georeg::georef::score_point;
using georeg::model::HeightMap;
using Eigen::Vector3d;

namespace {

// 40 m x 20 m map, 0.25 m cells, flat ground at 0; optional block [x0,x1] x [y0,y1] of height h.
HeightMap make_map(double x0 = 0, double x1 = 0, double y0 = 0, double y1 = 0, float h = 0) {
  HeightMap m(-10.0, -10.0, 0.25, 160, 80);
  for (int iy = 0; iy < m.ny(); ++iy) {
    for (int ix = 0; ix < m.nx(); ++ix) {
      const double x = m.center_x(ix), y = m.center_y(iy);
      const bool in_block = x >= x0 && x < x1 && y >= y0 && y < y1;
      m.data()[static_cast<std::size_t>(iy) * m.nx() + ix] = in_block ? h : 0.0f;
    }
  }
  return m;
}

const Vector3d kOrigin(0.0, 0.0, 10.0);

}  // namespace

TEST(Plausibility, PointOnGroundIsAHit) {
  const auto map = make_map();
  const auto s = score_point(map, kOrigin, Vector3d(10.0, 0.1, 0.02), PlausibilityConfig{});
  EXPECT_FALSE(s.outside_map);
  EXPECT_DOUBLE_EQ(s.c_ray, 1.0);
  EXPECT_DOUBLE_EQ(s.c_hit, 1.0);
  EXPECT_DOUBLE_EQ(s.c_p, 1.0);
}

TEST(Plausibility, PointOnWallIsAHitAlsoJustInFrontOfTheRasterisedWall) {
  const auto map = make_map(10.0, 15.0, -5.0, 5.0, 8.0f);
  for (double x : {10.05, 9.9}) {  // on the wall cell, and one cell in front of it
    const auto s = score_point(map, kOrigin, Vector3d(x, 0.1, 4.0), PlausibilityConfig{});
    EXPECT_GT(s.c_ray, 0.97) << x;
    EXPECT_DOUBLE_EQ(s.c_hit, 1.0) << x;
  }
}

TEST(Plausibility, WallMeasuredWhereModelHasOpenFieldIsNoHit) {
  const auto map = make_map();
  const auto s = score_point(map, kOrigin, Vector3d(10.0, 0.1, 4.0), PlausibilityConfig{});
  EXPECT_DOUBLE_EQ(s.c_hit, 0.0);
  EXPECT_DOUBLE_EQ(s.c_ray, 1.0);  // nothing in the model along the ray
  EXPECT_DOUBLE_EQ(s.c_p, 0.5);
}

TEST(Plausibility, OpenFieldMeasuredWhereModelHasBuildingLowersCRay) {
  const auto map = make_map(5.0, 8.0, -5.0, 5.0, 8.0f);
  const auto s = score_point(map, kOrigin, Vector3d(12.0, 0.1, 0.0), PlausibilityConfig{});
  EXPECT_LT(s.c_ray, 0.6);  // the ray enters the model block at ~5 m of ~15.6 m
  EXPECT_GT(s.c_ray, 0.3);
  EXPECT_DOUBLE_EQ(s.c_hit, 0.0);
}

TEST(Plausibility, RayThroughWindowIsNeitherPenalisedNorRewarded) {
  const auto map = make_map(10.0, 15.0, -5.0, 5.0, 8.0f);
  PlausibilityConfig cfg;
  const auto s = score_point(map, kOrigin, Vector3d(11.0, 0.1, 3.0), cfg);  // 1 m behind the facade
  EXPECT_TRUE(s.interior);
  // Adding the interior point to a scan leaves s_W unchanged.
  georeg::georef::ScanRays scan;
  scan.origin = kOrigin;
  scan.points = {{10.05f, 0.1f, 4.0f}, {10.0f, -2.0f, 0.0f}, {4.0f, 3.0f, 4.0f}};
  const auto base = georeg::georef::plausibility_score(map, {scan}, Eigen::Isometry3d::Identity(), cfg);
  scan.points.push_back({11.0f, 0.1f, 3.0f});
  const auto with = georeg::georef::plausibility_score(map, {scan}, Eigen::Isometry3d::Identity(), cfg);
  EXPECT_DOUBLE_EQ(base.s_W, with.s_W);
  EXPECT_EQ(with.interior, 1u);
  // Deep penetration (4 m behind the facade) is penalised through c_ray.
  const auto deep = score_point(map, kOrigin, Vector3d(14.0, 0.1, 3.0), cfg);
  EXPECT_FALSE(deep.interior);
  EXPECT_LT(deep.c_ray, 0.9);
}

TEST(Plausibility, AlignedLocalMapScoresHigherThanShiftedOne) {
  const auto map = make_map(10.0, 15.0, -5.0, 5.0, 8.0f);
  georeg::georef::ScanRays scan;
  scan.origin = kOrigin;
  for (double y = -4.5; y <= 4.5; y += 0.5) {
    for (double z = 0.5; z < 8.0; z += 0.5) scan.points.emplace_back(10.02f, float(y), float(z));  // facade
  }
  for (double x = 1.0; x < 9.5; x += 0.5) {
    for (double y = -9.0; y <= 9.0; y += 1.0) scan.points.emplace_back(float(x), float(y), 0.0f);  // ground
  }
  const PlausibilityConfig cfg;
  const double s0 = georeg::georef::plausibility_score(map, {scan}, Eigen::Isometry3d::Identity(), cfg).s_W;
  EXPECT_GT(s0, 0.95);
  for (double dx : {-2.0, 2.0}) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation().x() = dx;
    const double s = georeg::georef::plausibility_score(map, {scan}, T, cfg).s_W;
    EXPECT_LT(s, s0 - 0.1) << "shift " << dx;
  }
}

TEST(Plausibility, OutsideMapAndEmptyInputAreNotScored) {
  const auto map = make_map();
  const auto s = score_point(map, kOrigin, Vector3d(500.0, 0.0, 0.0), PlausibilityConfig{});
  EXPECT_TRUE(s.outside_map);
  const auto r = georeg::georef::plausibility_score(map, {}, Eigen::Isometry3d::Identity(), {});
  EXPECT_EQ(r.scans, 0u);
  EXPECT_DOUBLE_EQ(r.s_W, 0.0);
}

TEST(VoxelFilter, KeepsOnePointPerVoxelAndDropsNaN) {
  std::vector<Eigen::Vector3f> pts = {{0.1f, 0.1f, 0.1f}, {0.2f, 0.3f, 0.4f}, {0.6f, 0.1f, 0.1f},
                                      {std::nanf(""), 0.f, 0.f}, {-0.1f, 0.1f, 0.1f}};
  const auto out = georeg::georef::voxel_filter(pts, 0.5);
  EXPECT_EQ(out.size(), 3u);
}

TEST(Plausibility, BlockSkippingGivesExactlyThePlainScores) {
  // Buildings of several heights, an empty (NaN) patch, random rays from
  // sensors above and below roof height: passing over blocks must not change
  // a single term of any point.
  auto map = make_map(10.0, 15.0, -5.0, 5.0, 8.0f);
  for (int iy = 40; iy < 60; ++iy)
    for (int ix = 20; ix < 36; ++ix) map.data()[static_cast<std::size_t>(iy) * map.nx() + ix] = 3.0f;
  for (int iy = 5; iy < 9; ++iy)
    for (int ix = 100; ix < 110; ++ix) map.data()[static_cast<std::size_t>(iy) * map.nx() + ix] = std::nanf("");
  const auto blocks = georeg::georef::height_map_blocks(map);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ux(-9.9, 29.9), uy(-9.9, 9.9), uz(-0.5, 12.0);
  const PlausibilityConfig cfg;
  int hits = 0;
  for (int k = 0; k < 4000; ++k) {
    const Vector3d o(ux(rng), uy(rng), uz(rng) + 2.0), p(ux(rng), uy(rng), uz(rng));
    const auto a = score_point(map, o, p, cfg);
    const auto b = score_point(map, o, p, cfg, &blocks);
    ASSERT_EQ(a.outside_map, b.outside_map) << k;
    ASSERT_EQ(a.interior, b.interior) << k;
    ASSERT_EQ(a.c_ray, b.c_ray) << k;
    ASSERT_EQ(a.c_hit, b.c_hit) << k;
    ASSERT_EQ(a.d_pm, b.d_pm) << k;
    ASSERT_EQ(a.d_p, b.d_p) << k;
    hits += (a.c_hit == 1.0);
  }
  EXPECT_GT(hits, 50);  // the random rays include hits (ends on the model), not only misses
}

TEST(Plausibility, ScoreIsTheMeanOfPerScanMeansAndAStrideScoresEveryNthPoint) {
  // Several scans of different sizes and scores, scored in parallel: s_W must
  // be the mean over scans of the per-scan mean of c_p ([P] eq. 4), exactly as
  // point-by-point; point_stride k the same over every k-th point of each scan.
  const auto map = make_map(10.0, 15.0, -5.0, 5.0, 8.0f);
  const auto blocks = georeg::georef::height_map_blocks(map);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> ux(-9.0, 29.0), uy(-9.0, 9.0), uz(0.0, 9.0);
  std::vector<georeg::georef::ScanRays> scans(7);
  for (std::size_t k = 0; k < scans.size(); ++k) {
    scans[k].origin = Vector3d(ux(rng), uy(rng), 10.0);
    for (std::size_t j = 0; j < 50 + 37 * k; ++j) scans[k].points.emplace_back(float(ux(rng)), float(uy(rng)), float(uz(rng)));
  }
  const PlausibilityConfig cfg;
  for (std::size_t stride : {std::size_t(1), std::size_t(3), std::size_t(8)}) {
    double sum_scans = 0.0;
    std::size_t n_scans = 0, n_points = 0;
    for (const auto& scan : scans) {
      double sum = 0.0;
      std::size_t n = 0;
      for (std::size_t j = 0; j < scan.points.size(); j += stride) {
        const auto s = score_point(map, scan.origin, scan.points[j].cast<double>(), cfg, &blocks);
        if (s.outside_map || s.interior) continue;
        sum += s.c_p;
        ++n;
      }
      if (n == 0) continue;
      sum_scans += sum / double(n);
      ++n_scans;
      n_points += n;
    }
    const auto r = georeg::georef::plausibility_score(map, scans, Eigen::Isometry3d::Identity(), cfg, &blocks, stride);
    EXPECT_EQ(r.scans, n_scans) << stride;
    EXPECT_EQ(r.points, n_points) << stride;
    EXPECT_NEAR(r.s_W, sum_scans / double(n_scans), 1e-15) << stride;
  }
}
