// The model build pipeline ([P] III-A): files → polygons → triangles →
// samples → surfel map + height map; CRS rules and the map origin.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "model/test_files.h"
#include "georeg/common/error.h"
#include "georeg/io/las.h"
#include "georeg/model/citygml_reader.h"
#include "georeg/model/model_builder.h"
#include "georeg/model/raster_io.h"
#include "georeg/model/triangulate.h"

namespace georeg::model {
namespace {

namespace fs = std::filesystem;

using test::kData;
using test::kFzk;
constexpr double kGround = 111.8;  // FZK-Haus ground height

std::string temp_dir() {
  const fs::path dir = fs::path(::testing::TempDir()) / "georeg_model_builder_test";
  fs::create_directories(dir);
  return dir.string();
}

/// A 1 m GeoTIFF DEM around the FZK-Haus: x 457800..457900, y 5439040..5439140,
/// gently tilted plane through the ground height at the house.
std::string fzk_dem_tif() {
  const std::string path = temp_dir() + "/fzk_dem.tif";
  std::vector<float> z(100 * 100);
  for (int r = 0; r < 100; ++r)      // row 0 = south
    for (int c = 0; c < 100; ++c) {
      const double x = 457800.5 + c, y = 5439040.5 + r;
      z[static_cast<std::size_t>(r) * 100 + c] = static_cast<float>(kGround + 0.01 * (x - 457848.0) - 0.02 * (y - 5439088.0));
    }
  write_geotiff(path, RasterView{z.data(), 100, 100, 457800.0, 5439040.0, 1.0, true}, "EPSG:25832");
  return path;
}

double dem_plane(double x, double y) { return kGround + 0.01 * (x - 457848.0) - 0.02 * (y - 5439088.0); }

TEST(ModelBuilder, FzkHausWithDemBuildsSurfelsHeightMapAndCloud) {
  ModelSources src;
  src.citygml = {kFzk};
  src.dem = {fzk_dem_tif()};
  src.keep_cloud = true;
  src.quiet = true;
  const BuiltModel m = build_model(src);
  EXPECT_TRUE(same_horizontal_crs(m.crs, "EPSG:25832")) << m.crs;
  // Default origin: lower-left corner of model + DEM rounded down to 100 m.
  EXPECT_EQ(m.origin, Eigen::Vector3d(457800.0, 5439000.0, 100.0));
  const ModelStats& st = m.stats;
  EXPECT_EQ(st.polygons_per_type[static_cast<int>(SurfaceType::kWall)], 4u);
  EXPECT_EQ(st.polygons_per_type[static_cast<int>(SurfaceType::kRoof)], 2u);
  EXPECT_EQ(st.polygons_per_type[static_cast<int>(SurfaceType::kGround)], 1u);
  EXPECT_NEAR(st.area_per_type_m2[static_cast<int>(SurfaceType::kGround)], 120.0, 1e-6);
  EXPECT_EQ(st.samples, st.sampling.triangle_samples + st.sampling.dem_samples);
  EXPECT_EQ(st.samples, m.cloud.size());
  EXPECT_EQ(m.surfels.num_points(), st.samples);
  // DEM: 100 x 100 m at 0.1 m^2 cells, minus the 120 m^2 footprint.
  EXPECT_NEAR(static_cast<double>(st.sampling.dem_under_footprint) * 0.1, 120.0, 6.0);
  const int n_grid = static_cast<int>(std::ceil(100.0 / std::sqrt(0.1)));  // cells of <= 0.1 m^2
  EXPECT_EQ(st.sampling.dem_samples + st.sampling.dem_under_footprint, static_cast<std::size_t>(n_grid) * n_grid);
  EXPECT_EQ(st.sampling.dem_nodata, 0u);
  // Surfels exist on every level; the finest levels hold the most cells.
  ASSERT_EQ(st.surfels.size(), m.surfels.num_levels());
  for (std::size_t l = 0; l < st.surfels.size(); ++l) EXPECT_GT(st.surfels[l], 0u) << "level " << l;
  // Cloud: DEM points are ground at the DEM height, building points lie on the house.
  for (std::size_t i = 0; i < m.cloud.size(); i += 97) {
    const Eigen::Vector3d w = m.cloud.xyz[i].cast<double>() + m.origin;
    if (static_cast<SampleSource>(m.cloud_source[i]) == SampleSource::kTerrain) {
      EXPECT_EQ(m.cloud.label[i], static_cast<std::uint8_t>(sensors::Label::kGround));
      // Bilinear is exact on the plane between the outer cell centres.
      if (w.x() > 457800.5 && w.x() < 457899.5 && w.y() > 5439040.5 && w.y() < 5439139.5) {
        EXPECT_NEAR(w.z(), dem_plane(w.x(), w.y()), 1e-3);
      }
      EXPECT_FALSE(w.x() > 457842.05 && w.x() < 457853.95 && w.y() > 5439083.05 && w.y() < 5439092.95);  // footprint
    } else {
      EXPECT_GE(w.x(), 457842.0 - 1e-3);
      EXPECT_LE(w.x(), 457854.0 + 1e-3);
      EXPECT_GE(w.z(), kGround - 1e-3);
      EXPECT_LE(w.z(), 118.32);
    }
  }
  // Height map: ridge over the house, eaves above the walls, DEM elsewhere (map frame).
  const HeightMap& h = m.height_map;
  EXPECT_NEAR(h.height_at(457848.1 - m.origin.x(), 5439088.0 - m.origin.y()), 118.3177 - 100.0, 1e-3);
  EXPECT_NEAR(h.height_at(457848.1 - m.origin.x(), 5439083.0 - m.origin.y()), 115.4309 - 100.0, 0.2);
  const double gx = 457820.3, gy = 5439120.6;
  const double want = dem_plane(h.center_x(h.cell_x(gx - m.origin.x())) + m.origin.x(),
                                h.center_y(h.cell_y(gy - m.origin.y())) + m.origin.y()) - 100.0;
  EXPECT_NEAR(h.height_at(gx - m.origin.x(), gy - m.origin.y()), want, 1e-3);
  EXPECT_EQ(st.height_map_filled, static_cast<std::size_t>(h.nx()) * h.ny());
}

TEST(ModelBuilder, OriginOverrideShiftsTheMapFrame) {
  ModelSources src;
  src.citygml = {kFzk};
  src.keep_cloud = true;
  src.quiet = true;
  src.origin = Eigen::Vector3d(457840.0, 5439080.0, 110.0);
  const BuiltModel m = build_model(src);
  EXPECT_EQ(m.origin, *src.origin);
  EXPECT_EQ(m.stats.sampling.dem_samples, 0u);
  EXPECT_NEAR(m.bounds_map.min().x(), 2.0, 1e-6);
  EXPECT_NEAR(m.bounds_map.min().y(), 3.0, 1e-6);
  EXPECT_NEAR(m.bounds_map.min().z(), 1.8, 1e-6);
  EXPECT_NEAR(m.bounds_map.max().z(), 8.3177, 1e-3);
  // No DEM: cells outside the house stay empty.
  EXPECT_TRUE(std::isnan(m.height_map.height(0, 0)) || m.height_map.height(0, 0) >= 1.8f);
}

TEST(ModelBuilder, CrsRules) {
  // Different CRSs: the Zürich CityJSON (EPSG:2056) with the FZK-Haus (EPSG:25832).
  ModelSources mixed;
  mixed.citygml = {kFzk};
  mixed.cityjson = {kData + "/cityjson/zurich_subset_lod2.json"};
  mixed.quiet = true;
  try {
    build_model(mixed);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(e.message().find("differs"), std::string::npos) << e.what();
  }
  // --crs disagreeing with a file's CRS.
  ModelSources wrong;
  wrong.citygml = {kFzk};
  wrong.crs = "EPSG:25833";
  wrong.quiet = true;
  EXPECT_THROW(build_model(wrong), InputError);

  // A file without any CRS and no --crs: an InputError asking for --crs.
  const std::string xyz = temp_dir() + "/nocrs.xyz";
  {
    std::ofstream o(xyz);
    for (int r = 0; r < 5; ++r)
      for (int c = 0; c < 5; ++c) o << std::fixed << 457850.5 + c << " " << 5439100.5 + r << " " << 111.8 << "\n";
  }
  ModelSources bare;
  bare.dem = {xyz};
  bare.quiet = true;
  try {
    build_model(bare);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(e.message().find("--crs"), std::string::npos) << e.what();
  }
  bare.crs = "EPSG:25832";
  const BuiltModel ok = build_model(bare);
  EXPECT_GT(ok.stats.sampling.dem_samples, 200u);
  // With a model file declaring a CRS, the XYZ DEM is taken to be in it.
  ModelSources with_model;
  with_model.citygml = {kFzk};
  with_model.dem = {xyz};
  with_model.quiet = true;
  EXPECT_NO_THROW(build_model(with_model));
  // Inputs thousands of km apart (here: a DEM at the CRS origin) are refused, not allocated.
  const std::string far = temp_dir() + "/far.xyz";
  std::ofstream(far) << "0.5 0.5 10\n1.5 0.5 10\n0.5 1.5 10\n1.5 1.5 10\n";
  ModelSources apart;
  apart.citygml = {kFzk};
  apart.dem = {far};
  apart.quiet = true;
  EXPECT_THROW(build_model(apart), InputError);
  // No inputs at all.
  EXPECT_THROW(build_model(ModelSources{}), InputError);
}

TEST(ModelBuilder, AlsOnlyModelFromLasRoofPoints) {
  // ALS-like LAS: roof class 6 on the FZK-Haus roofs, ground class 2 around it.
  const CityModel fzk = read_citygml(kFzk);
  std::vector<Polygon> roofs;
  for (const Polygon& p : fzk.polygons)
    if (p.type == SurfaceType::kRoof) roofs.push_back(p);
  const std::vector<Triangle> tris = triangulate(roofs);
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  io::LasPoints las;
  const auto add = [&](const Eigen::Vector3d& p, std::uint8_t cls) {
    las.xyz.push_back(p);
    las.classification.push_back(cls);
  };
  for (const Triangle& t : tris) {
    const double area = 0.5 * (t.b - t.a).cross(t.c - t.a).norm();
    for (int i = 0; i < static_cast<int>(area * 6.0); ++i) {
      double l1 = u(rng), l2 = u(rng);
      if (l1 + l2 > 1.0) l1 = 1.0 - l1, l2 = 1.0 - l2;
      add(t.a + l1 * (t.b - t.a) + l2 * (t.c - t.a), 6);
    }
  }
  for (int i = 0; i < 2000; ++i) add({457820.0 + 60.0 * u(rng), 5439060.0 + 60.0 * u(rng), kGround}, 2);
  const std::size_t n = las.xyz.size();
  las.intensity.assign(n, 0);
  las.return_number.assign(n, 1);
  las.number_of_returns.assign(n, 1);
  las.flags.assign(n, 0);
  las.scan_angle_deg.assign(n, 0.0f);
  las.user_data.assign(n, 0);
  las.point_source_id.assign(n, 0);
  io::LasWriteOptions opts;
  opts.wkt = crs_to_wkt("EPSG:25832");
  const std::string path = temp_dir() + "/fzk_als.las";
  io::write_las(path, las, opts);

  ModelSources src;
  src.dem = {fzk_dem_tif()};
  src.als = {path};
  src.keep_cloud = true;
  src.quiet = true;
  const BuiltModel m = build_model(src);
  const ModelStats& st = m.stats;
  EXPECT_EQ(st.als.points_read, n);
  EXPECT_EQ(st.als.roof_points, n - 2000);
  EXPECT_EQ(st.als.roofs, 1u);
  EXPECT_GT(st.als.wall_samples, 1000u);
  EXPECT_EQ(st.als.roof_samples, n - 2000);
  EXPECT_EQ(st.samples, st.sampling.dem_samples + st.als.wall_samples + st.als.roof_samples);
  // The ALS roof stands in the height map (near the ridge) and walls reach down to the DEM.
  const HeightMap& h = m.height_map;
  EXPECT_GT(h.height_at(457848.0 - m.origin.x(), 5439088.0 - m.origin.y()), 117.5 - m.origin.z());
  EXPECT_NEAR(h.height_at(457830.0 - m.origin.x(), 5439120.0 - m.origin.y()),
              dem_plane(457830.0, 5439120.0) - m.origin.z(), 0.02);
}

}  // namespace
}  // namespace georeg::model
