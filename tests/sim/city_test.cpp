// Synthetic city, its model files, and cities from real tiles.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <set>

#include "georeg/model/citygml_reader.h"
#include "georeg/model/dem.h"
#include "georeg/model/polygon_area.h"
#include "georeg/model/raster_io.h"
#include "georeg/sim/city_files.h"
#include "georeg/sim/city_generator.h"
#include "georeg/sim/dem_writer.h"
#include "georeg/sim/world_from_model.h"
#include "sim/sim_test_util.h"

namespace georeg::sim {
namespace {

using model::SurfaceType;

CityConfig small_city() {
  CityConfig c;
  c.size_x_m = 260.0;
  c.size_y_m = 220.0;
  return c;
}

std::map<SurfaceType, double> areas(const std::vector<model::Polygon>& ps) {
  std::map<SurfaceType, double> a;
  for (const auto& p : ps) a[p.type] += model::polygon_area(p);
  return a;
}

std::string tmp_dir(const std::string& name) {
  const std::string d = std::string(GEOREG_BINARY_DIR) + "/sim_test_tmp/" + name;
  std::filesystem::create_directories(d);
  return d;
}

TEST(CityGenerator, DeterministicPerSeed) {
  const City a = generate_city(small_city(), 11), b = generate_city(small_city(), 11), c = generate_city(small_city(), 12);
  ASSERT_EQ(a.lod2.size(), b.lod2.size());
  for (std::size_t i = 0; i < a.lod2.size(); ++i) {
    EXPECT_EQ(a.lod2[i].id, b.lod2[i].id);
    ASSERT_EQ(a.lod2[i].rings, b.lod2[i].rings);
  }
  EXPECT_EQ(a.dem.z, b.dem.z);
  bool differ = a.lod2.size() != c.lod2.size();
  for (std::size_t i = 0; !differ && i < a.lod2.size(); ++i) differ = a.lod2[i].rings != c.lod2[i].rings;
  EXPECT_TRUE(differ);
}

TEST(CityGenerator, PlacedNearPoppelsdorfInUtm32) {
  const City c = generate_city(CityConfig{}, 1);
  EXPECT_EQ(c.crs, "EPSG:25832");
  EXPECT_NEAR(c.bounds.center().x(), 364600.0, 1.0);
  EXPECT_NEAR(c.bounds.center().y(), 5621300.0, 1.0);
  EXPECT_EQ(std::fmod(c.origin.x(), 100.0), 0.0);
  EXPECT_EQ(std::fmod(c.origin.y(), 100.0), 0.0);
  EXPECT_LE(c.origin.x(), c.bounds.min().x());
  EXPECT_GT(c.origin.x(), c.bounds.min().x() - 100.0);
}

TEST(CityGenerator, HasTheVarietyOfARealQuarter) {
  const City c = generate_city(CityConfig{}, 3);
  std::set<RoofShape> roofs;
  int with_holes = 0, l_or_u = 0, canyon = 0;
  for (const auto& b : c.buildings) {
    roofs.insert(b.roof);
    with_holes += b.footprint.size() > 1;
    l_or_u += b.footprint[0].size() == 6 || b.footprint[0].size() == 8;
    EXPECT_GE(b.top_z - b.ground_z, 4.0 - 1e-6) << b.id;
    EXPECT_LE(b.top_z - b.ground_z, 40.0 + 1e-6) << b.id;
    EXPECT_LE(b.eave_z, b.top_z);
  }
  for (const auto& s : c.streets) canyon += s.canyon;
  EXPECT_EQ(roofs.size(), 4u) << "flat, gabled, hipped and mono-pitch";
  EXPECT_GE(with_holes, 1) << "courtyard buildings (inner rings)";
  EXPECT_GE(l_or_u, 1);
  EXPECT_EQ(canyon, 1);
  std::set<BlockUse> uses;
  for (const auto& b : c.blocks) uses.insert(b.use);
  EXPECT_GE(uses.size(), 4u);
  EXPECT_GT(c.buildings.size(), 40u);
  // Heights vary.
  double lo = 1e9, hi = 0;
  for (const auto& b : c.buildings) lo = std::min(lo, b.top_z - b.ground_z), hi = std::max(hi, b.top_z - b.ground_z);
  EXPECT_LT(lo, 10.0);
  EXPECT_GT(hi, 20.0);
}

TEST(CityGenerator, BuildingsAreClosedAndOrientedOutward) {
  const City c = generate_city(small_city(), 5);
  std::map<std::string, Eigen::Vector3d> flux;  // Σ area vectors of a closed surface = 0
  for (const auto& p : c.lod2) {
    Eigen::Vector3d& f = flux.try_emplace(p.building, Eigen::Vector3d::Zero()).first->second;
    for (const auto& r : p.rings) f += 0.5 * model::newell_normal(r);
    Eigen::Vector3d n, cen;
    ASSERT_TRUE(model::polygon_plane(p, &n, &cen)) << p.id;
    if (p.type == SurfaceType::kRoof) { EXPECT_GT(n.z(), 0.1) << p.id; }
    if (p.type == SurfaceType::kGround) { EXPECT_LT(n.z(), -0.99) << p.id; }
    if (p.type == SurfaceType::kWall) { EXPECT_LT(std::abs(n.z()), 1e-9) << p.id; }
    EXPECT_LT(model::polygon_planarity_error(p), 1e-6) << p.id;
  }
  for (const auto& [id, f] : flux) EXPECT_LT(f.norm(), 1e-6) << id;
  // Volume by the divergence theorem equals footprint area x height for flat roofs.
  std::map<std::string, double> vol;
  for (const auto& p : c.lod2) {
    Eigen::Vector3d n, cen;
    model::polygon_plane(p, &n, &cen);
    vol[p.building] += cen.dot(n) * model::polygon_area(p) / 3.0;
  }
  int checked = 0;
  for (const auto& b : c.buildings) {
    if (b.roof != RoofShape::kFlat) continue;
    double area = 0;
    for (std::size_t r = 0; r < b.footprint.size(); ++r) {
      double a = 0;
      const auto& ring = b.footprint[r];
      for (std::size_t i = 0; i < ring.size(); ++i)
        a += ring[i].x() * ring[(i + 1) % ring.size()].y() - ring[(i + 1) % ring.size()].x() * ring[i].y();
      area += 0.5 * a;  // holes are clockwise: negative
    }
    EXPECT_NEAR(vol[b.id], area * (b.top_z - b.ground_z), 1e-3 * vol[b.id] + 1.0) << b.id;
    ++checked;
  }
  EXPECT_GT(checked, 3);
}

TEST(CityGenerator, DemIsGentleTerrainCoveringTheCity) {
  const City c = generate_city(small_city(), 9);
  const auto& d = c.dem;
  EXPECT_LE(d.x_min, c.bounds.min().x());
  EXPECT_GE(d.x_max(), c.bounds.max().x());
  EXPECT_LE(d.y_min(), c.bounds.min().y());
  EXPECT_GE(d.y_max, c.bounds.max().y());
  double lo = 1e9, hi = -1e9, max_slope = 0;
  for (int r = 0; r < d.rows; ++r)
    for (int col = 0; col + 1 < d.cols; ++col) {
      lo = std::min<double>(lo, d.at(col, r));
      hi = std::max<double>(hi, d.at(col, r));
      max_slope = std::max<double>(max_slope, std::abs(d.at(col + 1, r) - d.at(col, r)) / d.cell_x);
    }
  EXPECT_GT(hi - lo, 0.3);
  EXPECT_LT(hi - lo, 2.0 * small_city().terrain_relief_m + 1e-6);
  EXPECT_LT(max_slope, 0.06);
  EXPECT_NEAR(0.5 * (lo + hi), small_city().terrain_base_m, small_city().terrain_relief_m);
  // Buildings stand on the terrain: their ground is at the lowest DEM height under them.
  for (const auto& b : c.buildings)
    for (const auto& p : b.footprint[0]) EXPECT_LE(b.ground_z, d.height_at(p.x(), p.y()) + 1e-9);
}

TEST(CityGmlWriter, ReadsBackThroughTheModelReader) {
  const City c = generate_city(small_city(), 21);
  const std::string dir = tmp_dir("citygml");
  for (bool solid : {false, true}) {
    CityGmlWriterOptions opt;
    opt.write_solid = solid;
    const std::string path = dir + (solid ? "/solid.gml" : "/plain.gml");
    write_citygml(path, c.lod2, c.crs, opt);
    const model::CityModel m = model::read_citygml(path);
    EXPECT_EQ(m.crs, "EPSG:25832");
    ASSERT_EQ(m.polygons.size(), c.lod2.size()) << (solid ? "with lod2Solid xlinks" : "boundary surfaces only");
    const auto a = areas(c.lod2), b = areas(m.polygons);
    for (SurfaceType t : {SurfaceType::kWall, SurfaceType::kRoof, SurfaceType::kGround}) {
      ASSERT_TRUE(b.count(t));
      EXPECT_NEAR(b.at(t), a.at(t), 1e-4 * a.at(t)) << model::surface_type_name(t);
    }
    std::set<std::string> buildings;
    for (const auto& p : m.polygons) buildings.insert(p.building);
    EXPECT_EQ(buildings.size(), c.buildings.size());
  }
}

TEST(DemWriter, GeoTiffReadsBackWithCrsAndGeotransform) {
  const City c = generate_city(small_city(), 2);
  const std::string path = tmp_dir("dem") + "/dem.tif";
  write_dem_geotiff(path, c.dem, c.crs);
  const model::Dem d = model::read_dem(path);
  EXPECT_EQ(d.cols, c.dem.cols);
  EXPECT_EQ(d.rows, c.dem.rows);
  EXPECT_DOUBLE_EQ(d.x_min, c.dem.x_min);
  EXPECT_DOUBLE_EQ(d.y_max, c.dem.y_max);
  EXPECT_FALSE(d.crs_wkt.empty());
  for (double x : {c.bounds.min().x() + 3.3, c.bounds.center().x(), c.bounds.max().x() - 7.1})
    EXPECT_NEAR(d.height_at(x, c.bounds.center().y()), c.dem.height_at(x, c.bounds.center().y()), 1e-4);
}

TEST(CityFromModel, RealNrwTileGetsADemConsistentWithItsBuildings) {
  const City c = city_from_model({test::shared("citygml/LoD2_32_356_5655_1_NW.gml")}, {});
  EXPECT_EQ(c.crs, "EPSG:25832");
  EXPECT_FALSE(c.synthetic);
  EXPECT_GT(c.buildings.size(), 150u);
  EXPECT_EQ(std::fmod(c.origin.x(), 100.0), 0.0);
  EXPECT_GE(c.bounds.min().x(), 356000.0 - 1.0);
  EXPECT_LE(c.bounds.max().x(), 357000.0 + 60.0);
  // The synthesised DEM passes through each building's ground height at its centre.
  double zlo = 1e9, zhi = -1e9;
  for (const auto& b : c.buildings) {
    zlo = std::min(zlo, b.ground_z);
    zhi = std::max(zhi, b.ground_z);
  }
  int checked = 0;
  for (const auto& b : c.buildings) {
    if (b.footprint.empty()) continue;
    Eigen::Vector2d m = Eigen::Vector2d::Zero();
    for (const auto& p : b.footprint[0]) m += p;
    m /= static_cast<double>(b.footprint[0].size());
    const double h = c.dem.height_at(m.x(), m.y());
    EXPECT_NEAR(h, b.ground_z, 1.0) << b.id;  // cell-centre sampling of the IDW surface
    ++checked;
  }
  EXPECT_GT(checked, 100);
  for (float z : c.dem.z) {
    EXPECT_GE(z, zlo - 1e-3);
    EXPECT_LE(z, zhi + 1e-3);
  }
}

TEST(CityFromModel, UsesGivenDemFiles) {
  const City c = city_from_model({test::shared("citygml/LoD2_32_324_5729_1_NW.gml")},
                                 {test::shared("dem/3dm_32_324_5729_1_nw_min.asc")});
  EXPECT_EQ(c.dem.cols, 50);
  EXPECT_EQ(c.dem.rows, 50);
  EXPECT_EQ(c.buildings.size(), 1u);
}

TEST(CityFiles, WritesModelDemAndAls) {
  CityConfig cc;
  cc.size_x_m = cc.size_y_m = 120.0;
  const City c = generate_city(cc, 4);
  WorldConfig wc;
  wc.ground_cell_m = 1.0;
  const World w = build_world(c, wc, 4);
  const RayCaster rc(w);
  CityFilesConfig fc;
  fc.als_config.margin_m = wc.ground_margin_m;
  const std::string dir = tmp_dir("files");
  const CityFiles f = write_city_files(c, dir, &rc, fc, 4);
  EXPECT_TRUE(std::filesystem::exists(f.citygml));
  EXPECT_TRUE(std::filesystem::exists(f.dem));
  ASSERT_TRUE(std::filesystem::exists(f.als));
  // ALS: density, classes, roofs above ground.
  const AlsPoints als = simulate_als(rc, fc.als_config, 4);
  std::map<int, std::size_t> cls;
  std::size_t first = 0, high_roof = 0;
  for (std::size_t i = 0; i < als.xyz.size(); ++i) {
    ++cls[als.classification[i]];
    first += als.return_number[i] == 1;
    const Eigen::Vector3d p = als.xyz[i] - w.origin;
    const double above = p.z() - w.ground_height(p.x(), p.y());
    if (als.classification[i] == 6) high_roof += above > 2.5;
    if (als.classification[i] == 2) { EXPECT_NEAR(above, 0.0, 0.2); }
  }
  // Building points are roofs (and a few facade / overhang points near the ground).
  EXPECT_GT(static_cast<double>(high_roof) / static_cast<double>(cls[6]), 0.9);
  const double density = static_cast<double>(first) / (cc.size_x_m * cc.size_y_m);
  EXPECT_GT(density, 4.0);
  EXPECT_LT(density, 10.0);
  EXPECT_GT(cls[2], 1000u);
  EXPECT_GT(cls[6], 1000u);
  EXPECT_EQ(std::filesystem::file_size(f.als), 375 + 54 + (model::crs_to_wkt(c.crs).size() + 1) + 30 * als.xyz.size());
}

}  // namespace
}  // namespace georeg::sim
