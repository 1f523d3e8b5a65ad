#include "georeg/geo/converter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <thread>

#include "georeg/common/error.h"
#include "georeg/geo/operation.h"

namespace georeg::geo {
namespace {

constexpr double kDeg = M_PI / 180.0;

// Frankfurt am Main: lon 8.6821, lat 50.1109 -> ETRS89 / UTM 32N.
TEST(GeoConverter, KnownPointInUtm32) {
  GeoConverter conv("EPSG:25832");
  const Eigen::Vector3d w = conv.to_world(50.1109, 8.6821, 150.0);
  EXPECT_NEAR(w.x(), 477269.508, 1e-3);
  EXPECT_NEAR(w.y(), 5551009.575, 1e-3);
  EXPECT_EQ(conv.world_srs().horizontal_epsg, 25832);
  EXPECT_NE(conv.horizontal_operation().find("UTM zone 32N"), std::string::npos)
      << conv.horizontal_operation();
}

// Bern, old observatory: the origin of the Swiss LV95 grid (E 2600000, N 1200000),
// WGS 84 coordinates as published by swisstopo; within 0.1 m (PROJ's
// CH1903+ -> WGS 84 Helmert transformation is accurate to ~1 m).
TEST(GeoConverter, AxisOrderInSwissGrid) {
  GeoConverter conv("EPSG:2056");
  const Eigen::Vector3d w = conv.to_world(46.9510827861, 7.4386324175, 500.0);
  EXPECT_NEAR(w.x(), 2600000.0, 0.1);
  EXPECT_NEAR(w.y(), 1200000.0, 0.1);
}

TEST(GeoConverter, RoundTripsInEveryHeightMode) {
  const HeightMode modes[] = {HeightMode::kAuto, HeightMode::kGeoidGrid, HeightMode::kConstantOffset,
                              HeightMode::kEllipsoidal};
  const double pts[][3] = {{50.1109, 8.6821, 150.0}, {51.0, 6.95, 45.3}, {47.9, 12.5, 2500.0},
                           {54.5, 9.1, -20.0}};
  for (HeightMode mode : modes) {
    GeoConfig cfg;
    cfg.height_mode = mode;
    cfg.height_offset_m = 47.25;
    GeoConverter conv("urn:adv:crs:ETRS89_UTM32*DE_DHHN2016_NH*GCG2016", cfg);
    for (const auto& p : pts) {
      const Eigen::Vector3d w = conv.to_world(p[0], p[1], p[2]);
      const Geodetic g = conv.to_geodetic(w);
      EXPECT_NEAR(g.lat_deg, p[0], 1e-10);
      EXPECT_NEAR(g.lon_deg, p[1], 1e-10);
      EXPECT_NEAR(g.h_m, p[2], 1e-6);
      // world -> geodetic -> world is the identity too (mm at UTM scale).
      EXPECT_LT((conv.to_world(g) - w).norm(), 1e-6);
      EXPECT_NEAR(p[2] - w.z(), conv.height_offset(p[0], p[1]), 1e-6);
    }
  }
}

TEST(GeoConverter, Egm96UndulationInGermanyIsAbout47m) {
  GeoConverter conv("EPSG:25832");
  const double n_frankfurt = conv.geoid_undulation(50.1109, 8.6821);
  const double n_koeln = conv.geoid_undulation(50.94, 6.96);
  EXPECT_GT(n_frankfurt, 46.5);
  EXPECT_LT(n_frankfurt, 48.5);
  EXPECT_GT(n_koeln, 45.5);
  EXPECT_LT(n_koeln, 48.5);
  EXPECT_NE(n_frankfurt, n_koeln);  // a grid, not a constant
  // EPSG:25832 names no vertical CRS: auto mode uses the geoid grid.
  const Eigen::Vector3d w = conv.to_world(50.1109, 8.6821, 150.0);
  EXPECT_NEAR(w.z(), 150.0 - n_frankfurt, 1e-9);
  EXPECT_NE(conv.height_source().find("egm96_15.gtx"), std::string::npos) << conv.height_source();
}

TEST(GeoConverter, ExplicitGridPathEqualsDefault) {
  GeoConfig cfg;
  cfg.height_mode = HeightMode::kGeoidGrid;
  cfg.geoid_grid = "/usr/share/proj/egm96_15.gtx";
  GeoConverter a("EPSG:25832", cfg), b("EPSG:25832");
  EXPECT_DOUBLE_EQ(a.geoid_undulation(50.1109, 8.6821), b.geoid_undulation(50.1109, 8.6821));
  EXPECT_NEAR(a.to_world(50.1109, 8.6821, 150.0).z(), b.to_world(50.1109, 8.6821, 150.0).z(), 1e-9);
}

TEST(GeoConverter, MissingGeoidGridIsAnInputError) {
  GeoConfig cfg;
  cfg.height_mode = HeightMode::kGeoidGrid;
  cfg.geoid_grid = "/nonexistent/gcg2016.tif";
  try {
    GeoConverter conv("EPSG:25832", cfg);
    FAIL() << "accepted a missing grid";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), "/nonexistent/gcg2016.tif");
    EXPECT_EQ(e.where(), "field 'geoid_grid'");
  }
}

// PROJ's own answer for EPSG:4979 -> EPSG:25832+7837 without the GCG2016
// grid installed is a ballpark vertical transformation, i.e. H = h (48 m off).
TEST(GeoConverter, RefusesBallparkHeightTransformation) {
  const auto ops = list_operations("EPSG:4979", "EPSG:25832+7837");
  ASSERT_FALSE(ops.empty());
  bool any_ballpark = false, any_exact = false;
  for (const auto& op : ops) {
    any_ballpark |= op.ballpark;
    any_exact |= op.instantiable && !op.ballpark;
  }
  EXPECT_TRUE(any_ballpark);
  if (any_exact) GTEST_SKIP() << "this system has the GCG2016 grid; nothing to refuse";

  EXPECT_THROW(best_exact_operation("EPSG:4979", "EPSG:25832+7837"), InputError);

  GeoConverter conv("urn:adv:crs:ETRS89_UTM32*DE_DHHN2016_NH*GCG2016");
  const std::string src = conv.height_source();
  EXPECT_NE(src.find("ballpark"), std::string::npos) << src;
  EXPECT_NE(src.find("refused"), std::string::npos) << src;
  EXPECT_NE(src.find("egm96_15.gtx"), std::string::npos) << src;
  EXPECT_NE(src.find("GCG2016"), std::string::npos) << src;  // tells which grid would be better
  const double n = conv.geoid_undulation(50.1109, 8.6821);
  const Eigen::Vector3d w = conv.to_world(50.1109, 8.6821, 150.0);
  EXPECT_NEAR(w.z(), 150.0 - n, 1e-9);  // not the ballpark H = h
  EXPECT_GT(150.0 - w.z(), 40.0);
}

TEST(GeoConverter, ExactPipelineIsAccepted) {
  const OperationInfo op = best_exact_operation("EPSG:4979", "EPSG:25832");
  EXPECT_FALSE(op.ballpark);
  EXPECT_TRUE(op.instantiable);
  EXPECT_NE(op.proj_string.find("+proj=utm"), std::string::npos) << op.proj_string;
  EXPECT_NE(op.proj_string.find("+zone=32"), std::string::npos) << op.proj_string;
}

// Mount Dillon / Tobago Grid: PROJ knows no datum shift to WGS 84, only a
// ballpark geographic offset (i.e. a datum shift of zero).
TEST(GeoConverter, RefusesBallparkHorizontalTransformation) {
  try {
    GeoConverter conv("EPSG:2066");
    FAIL() << "accepted a ballpark datum shift";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("allpark"), std::string::npos) << e.what();
  }
}

TEST(GeoConverter, ConstantOffsetAndEllipsoidalModes) {
  GeoConfig cfg;
  cfg.height_mode = HeightMode::kConstantOffset;
  cfg.height_offset_m = 47.5;
  GeoConverter c1("EPSG:25832", cfg);
  EXPECT_DOUBLE_EQ(c1.to_world(50.1109, 8.6821, 150.0).z(), 150.0 - 47.5);
  EXPECT_NE(c1.height_source().find("constant"), std::string::npos);
  cfg.height_mode = HeightMode::kEllipsoidal;
  GeoConverter c2("EPSG:25832", cfg);
  EXPECT_DOUBLE_EQ(c2.to_world(50.1109, 8.6821, 150.0).z(), 150.0);
  // Horizontal is independent of the height mode.
  EXPECT_DOUBLE_EQ(c1.to_world(50.1109, 8.6821, 150.0).x(), c2.to_world(50.1109, 8.6821, 0.0).x());
}

// gamma = atan(tan(lon - lon0) sin(lat)) for transverse Mercator (first order,
// error ~ dlon^3: < 1e-7 rad within 1 deg of the central meridian).
TEST(GeoConverter, MeridianConvergenceMatchesTransverseMercator) {
  GeoConverter conv("EPSG:25832");  // central meridian 9 E
  for (const double lat : {47.5, 50.1109, 54.0}) {
    for (const double lon : {8.0, 8.6821, 9.0, 9.8}) {
      const double expected = std::atan(std::tan((lon - 9.0) * kDeg) * std::sin(lat * kDeg));
      EXPECT_NEAR(conv.meridian_convergence(lat, lon), expected, 1e-7) << lat << " " << lon;
    }
  }
  // West of the central meridian grid north lies west of true north: gamma < 0.
  EXPECT_LT(conv.meridian_convergence(50.1109, 8.6821), -0.004);
  EXPECT_GT(conv.meridian_convergence(50.1109, 9.5), 0.003);
}

// yaw_grid = yaw_enu + gamma: true east (yaw_enu = 0) points along grid angle gamma.
TEST(GeoConverter, EnuYawToGridYaw) {
  GeoConverter conv("EPSG:25832");
  const double lat = 50.1109, lon = 8.2;
  const Eigen::Vector3d a = conv.to_world(lat, lon - 1e-4, 0.0);
  const Eigen::Vector3d b = conv.to_world(lat, lon + 1e-4, 0.0);
  const double grid_yaw_of_east = std::atan2(b.y() - a.y(), b.x() - a.x());
  EXPECT_NEAR(grid_yaw_of_east, 0.0 + conv.meridian_convergence(lat, lon), 1e-6);
}

TEST(GeoConverter, BadArguments) {
  GeoConverter conv("EPSG:25832");
  EXPECT_THROW(conv.to_world(NAN, 8.0, 0.0), std::invalid_argument);
  EXPECT_THROW(conv.to_world(50.0, INFINITY, 0.0), std::invalid_argument);
  EXPECT_THROW(conv.to_world(91.0, 8.0, 0.0), std::invalid_argument);
  EXPECT_THROW(conv.to_geodetic(Eigen::Vector3d(NAN, 0, 0)), std::invalid_argument);
  EXPECT_THROW(GeoConverter("EPSG:4326"), InputError);  // not projected
  EXPECT_THROW(GeoConverter("nonsense"), InputError);
  GeoConfig cfg;
  cfg.gnss_crs = "EPSG:4326";  // 2D: no ellipsoidal height
  EXPECT_THROW(GeoConverter("EPSG:25832", cfg), InputError);
}

TEST(GeoConverter, CopiesShareStateAndAreThreadSafe) {
  const GeoConverter conv("EPSG:25832");
  const Eigen::Vector3d ref = conv.to_world(50.1109, 8.6821, 150.0);
  double worst[2] = {0, 0};
  auto work = [&](int k) {
    GeoConverter copy = conv;
    for (int i = 0; i < 300; ++i) {
      const Eigen::Vector3d w = copy.to_world(50.1109, 8.6821, 150.0);
      worst[k] = std::max(worst[k], (w - ref).norm());
      copy.to_geodetic(w);
    }
  };
  std::thread t0(work, 0), t1(work, 1);
  t0.join();
  t1.join();
  EXPECT_EQ(worst[0], 0.0);
  EXPECT_EQ(worst[1], 0.0);
}

}  // namespace
}  // namespace georeg::geo
