// DEM reading, mosaicking, hole filling and bilinear interpolation ([P] III-A).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "georeg/common/error.h"
#include "georeg/model/dem.h"
#include "georeg/model/raster_io.h"

namespace georeg::model {
namespace {

namespace fs = std::filesystem;

const std::string kAsc = std::string(GEOREG_SHARED_DATA_DIR) + "/dem/3dm_32_324_5729_1_nw_min.asc";

std::string temp_path(const std::string& name) {
  const fs::path dir = fs::path(::testing::TempDir()) / "georeg_dem_test";
  fs::create_directories(dir);
  return (dir / name).string();
}

// A tilted plane: z = 50 + 0.02 x − 0.03 y (x, y relative to 356000 / 5655000).
double plane(double x, double y) { return 50.0 + 0.02 * (x - 356000.0) - 0.03 * (y - 5655000.0); }

/// A planar DEM of n × n cells of `cell` m with its lower-left corner at (x0, y0).
Dem plane_dem(int n, double cell, double x0 = 356000.0, double y0 = 5655000.0) {
  Dem d;
  d.source = "plane";
  d.crs_wkt = crs_to_wkt("EPSG:25832");
  d.cols = d.rows = n;
  d.cell_x = d.cell_y = cell;
  d.x_min = x0;
  d.y_max = y0 + n * cell;
  d.z.resize(static_cast<std::size_t>(n) * n);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) d.at(c, r) = static_cast<float>(plane(d.center_x(c), d.center_y(r)));
  return d;
}

/// Writes the cell centres of `d` as XYZ lines, shuffled; `skip` cells are left out.
std::string xyz_text(const Dem& d, std::mt19937& rng, const std::vector<std::pair<int, int>>& skip = {},
                     const std::string& separator = " ") {
  std::vector<std::string> lines;
  for (int r = 0; r < d.rows; ++r)
    for (int c = 0; c < d.cols; ++c) {
      if (std::find(skip.begin(), skip.end(), std::make_pair(c, r)) != skip.end()) continue;
      std::ostringstream l;
      l.precision(12);
      l << d.center_x(c) << separator << d.center_y(r) << separator << d.at(c, r);
      lines.push_back(l.str());
    }
  std::shuffle(lines.begin(), lines.end(), rng);
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  return out;
}

TEST(Dem, ReadsEsriAsciiGridWithPrj) {
  const Dem dem = read_dem(kAsc);
  EXPECT_EQ(dem.cols, 50);
  EXPECT_EQ(dem.rows, 50);
  EXPECT_DOUBLE_EQ(dem.cell_x, 20.0);
  EXPECT_DOUBLE_EQ(dem.cell_y, 20.0);
  EXPECT_DOUBLE_EQ(dem.x_min, 324000.0);
  EXPECT_DOUBLE_EQ(dem.y_min(), 5729000.0);
  EXPECT_TRUE(same_horizontal_crs(dem.crs_wkt, "EPSG:25832")) << dem.crs_wkt;
  EXPECT_FALSE(same_horizontal_crs(dem.crs_wkt, "EPSG:25833"));

  // Independent parse of the ASCII grid: header of 6 lines, then rows north → south.
  std::ifstream in(kAsc);
  std::string key;
  double value = 0.0, nodata = 0.0;
  for (int i = 0; i < 6; ++i) {
    in >> key >> value;
    if (key == "NODATA_value") nodata = value;
  }
  std::size_t nodata_cells = 0;
  for (int r = 0; r < 50; ++r)
    for (int c = 0; c < 50; ++c) {
      ASSERT_TRUE(in >> value);
      if (value == nodata) {
        ++nodata_cells;
        EXPECT_TRUE(std::isnan(dem.at(c, r)));
      } else {
        EXPECT_NEAR(dem.at(c, r), value, 1e-4) << c << "," << r;
        // At a cell centre the interpolation returns the cell value.
        EXPECT_NEAR(dem.height_at(dem.center_x(c), dem.center_y(r)), value, 1e-4);
      }
    }
  EXPECT_EQ(dem.valid_cells(), 2500 - nodata_cells);
}

TEST(Dem, BilinearIsExactOnPlanesAndNanOutside) {
  const Dem dem = plane_dem(20, 1.0);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.5, 19.5);  // between the outer cell centres
  for (int i = 0; i < 200; ++i) {
    const double x = 356000.0 + u(rng), y = 5655000.0 + u(rng);
    EXPECT_NEAR(dem.height_at(x, y), plane(x, y), 1e-4);
  }
  EXPECT_TRUE(std::isnan(dem.height_at(355999.9, 5655010.0)));
  EXPECT_TRUE(std::isnan(dem.height_at(356010.0, 5655020.1)));
  // Within half a cell of the border the edge values are extended, not extrapolated.
  EXPECT_NEAR(dem.height_at(356000.1, 5655010.0), dem.height_at(356000.5, 5655010.0), 1e-6);
}

TEST(Dem, BilinearNeverTurnsNoDataIntoHeights) {
  Dem dem = plane_dem(10, 1.0);
  dem.at(4, 4) = std::numeric_limits<float>::quiet_NaN();
  // Inside the NoData cell: no height.
  EXPECT_TRUE(std::isnan(dem.height_at(dem.center_x(4), dem.center_y(4))));
  EXPECT_TRUE(std::isnan(dem.height_at(dem.center_x(4) + 0.4, dem.center_y(4) - 0.4)));
  // Next to it: the renormalised average of the valid neighbours, within their range (never 0).
  const double x = dem.center_x(3) + 0.4, y = dem.center_y(3) - 0.4;
  const double h = dem.height_at(x, y);
  ASSERT_FALSE(std::isnan(h));
  const double lo = std::min({dem.at(3, 3), dem.at(3, 4), dem.at(4, 3)});
  const double hi = std::max({dem.at(3, 3), dem.at(3, 4), dem.at(4, 3)});
  EXPECT_GE(h, lo - 1e-6);
  EXPECT_LE(h, hi + 1e-6);
}

TEST(Dem, XyzUnsortedDescendingWithGapsAndNoData) {
  std::mt19937 rng(3);
  const Dem truth = plane_dem(12, 1.0);
  // Missing points (1, 1) and (5, 7) and a -9999 point at (8, 2).
  std::string text = "X Y Z\n" + xyz_text(truth, rng, {{1, 1}, {5, 7}, {8, 2}}, "\t");
  {
    std::ostringstream l;
    l.precision(12);
    l << truth.center_x(8) << " " << truth.center_y(2) << " -9999\n";
    text += l.str();
  }
  const Dem dem = read_xyz_dem_string(text, "plane.xyz");
  EXPECT_EQ(dem.cols, 12);
  EXPECT_EQ(dem.rows, 12);
  EXPECT_NEAR(dem.cell_x, 1.0, 1e-9);
  EXPECT_NEAR(dem.x_min, truth.x_min, 1e-6);
  EXPECT_NEAR(dem.y_max, truth.y_max, 1e-6);
  EXPECT_TRUE(dem.crs_wkt.empty());
  for (int r = 0; r < 12; ++r)
    for (int c = 0; c < 12; ++c) {
      const bool missing = (c == 1 && r == 1) || (c == 5 && r == 7) || (c == 8 && r == 2);
      if (missing)
        EXPECT_TRUE(std::isnan(dem.at(c, r))) << c << "," << r;
      else
        EXPECT_NEAR(dem.at(c, r), truth.at(c, r), 1e-4);
    }
  // Descending rows, comma separated: same grid.
  std::string desc;
  for (int r = 0; r < truth.rows; ++r)
    for (int c = truth.cols - 1; c >= 0; --c) {
      std::ostringstream l;
      l.precision(12);
      l << truth.center_x(c) << "," << truth.center_y(r) << "," << truth.at(c, r) << "\n";
      desc += l.str();
    }
  const Dem d2 = read_xyz_dem_string(desc, "desc.xyz");
  EXPECT_EQ(d2.valid_cells(), 144u);
  EXPECT_NEAR(d2.height_at(356006.3, 5655004.2), plane(356006.3, 5655004.2), 1e-4);
}

TEST(Dem, XyzErrorsNameTheLine) {
  try {
    read_xyz_dem_string("1 2 3\n2 2 3\n3 2 x\n", "bad.xyz");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), "bad.xyz");
    EXPECT_EQ(e.where(), "line 3");
    EXPECT_NE(e.message().find("expected 3 numbers"), std::string::npos) << e.what();
  }
  try {
    read_xyz_dem_string("0 0 1\n1 0 1\n2 0 1\n3 0 1\n4 0 1\n5 0 1\n2.5 0 1\n", "offgrid.xyz");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "line 7");
    EXPECT_NE(e.message().find("off the regular grid"), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_xyz_dem_string("1 2\n", "short.xyz"), InputError);
  EXPECT_THROW(read_xyz_dem_string("# only a comment\n\n", "empty.xyz"), InputError);
  EXPECT_THROW(read_xyz_dem_string("5 5 1\n5 5 2\n", "onepoint.xyz"), InputError);
  try {
    read_xyz_dem_string("0 0 1\n1 0 1e39\n", "overflow.xyz");  // beyond float
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "line 2");
  }
  EXPECT_THROW(read_xyz_dem_string("0 0 1\n1 0 1\n1e300 0 1\n", "far.xyz"), InputError);  // no int-sized grid
  DemConfig small;
  small.max_cells = 100;
  EXPECT_THROW(read_xyz_dem_string("0 0 1\n1 0 1\n0 1 1\n1000 1000 1\n", "huge.xyz", small), InputError);
}

TEST(Dem, FillsSmallHolesExactlyOnPlanesAndReportsLargeOnes) {
  Dem dem = plane_dem(40, 1.0);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int r = 10; r < 13; ++r)  // 3 x 3 hole: filled
    for (int c = 10; c < 13; ++c) dem.at(c, r) = nan;
  dem.at(30, 5) = nan;           // single cell: filled
  for (int r = 20; r < 28; ++r)  // 8 x 8 hole: too large for 5
    for (int c = 5; c < 13; ++c) dem.at(c, r) = nan;
  dem.at(0, 30) = nan;           // touches the border: never filled
  dem.at(1, 30) = nan;
  const DemHoles holes = fill_dem_holes(dem, 5);
  EXPECT_EQ(holes.filled_holes, 2u);
  EXPECT_EQ(holes.filled_cells, 10u);
  EXPECT_EQ(holes.open_holes, 2u);
  EXPECT_EQ(holes.open_cells, 66u);
  EXPECT_DOUBLE_EQ(holes.open_area_m2, 66.0);
  for (int r = 10; r < 13; ++r)
    for (int c = 10; c < 13; ++c) EXPECT_NEAR(dem.at(c, r), plane(dem.center_x(c), dem.center_y(r)), 1e-4);
  EXPECT_NEAR(dem.at(30, 5), plane(dem.center_x(30), dem.center_y(5)), 1e-4);
  EXPECT_TRUE(std::isnan(dem.at(8, 24)));
  EXPECT_TRUE(std::isnan(dem.at(0, 30)));
  EXPECT_EQ(dem.holes.open_cells, 66u);
  // A larger limit fills the 8 x 8 hole too (still exactly, the DEM is a plane).
  const DemHoles again = fill_dem_holes(dem, 8);
  EXPECT_EQ(again.filled_holes, 1u);
  EXPECT_NEAR(dem.at(8, 24), plane(dem.center_x(8), dem.center_y(24)), 1e-4);
}

TEST(Dem, MosaicOfAlignedTiles) {
  const Dem whole = plane_dem(20, 1.0);
  Dem a = plane_dem(10, 1.0), b = plane_dem(10, 1.0, 356010.0, 5655000.0), c = plane_dem(10, 1.0, 356000.0, 5655010.0);
  a.source = "a", b.source = "b", c.source = "c";
  const Dem m = mosaic_dems({a, b, c});
  EXPECT_EQ(m.cols, 20);
  EXPECT_EQ(m.rows, 20);
  EXPECT_DOUBLE_EQ(m.x_min, 356000.0);
  EXPECT_DOUBLE_EQ(m.y_max, 5655020.0);
  EXPECT_EQ(m.valid_cells(), 300u);  // the north-east quarter has no tile
  EXPECT_NEAR(m.height_at(356012.3, 5655003.4), whole.height_at(356012.3, 5655003.4), 1e-4);
  EXPECT_NEAR(m.height_at(356010.1, 5655004.2), whole.height_at(356010.1, 5655004.2), 1e-4);  // across the a|b seam
  EXPECT_NEAR(m.height_at(356004.4, 5655010.2), whole.height_at(356004.4, 5655010.2), 1e-4);  // across the a|c seam
  EXPECT_TRUE(std::isnan(m.height_at(356015.0, 5655015.0)));

  Dem shifted = plane_dem(10, 1.0, 356010.5, 5655000.0);
  shifted.source = "shifted";
  EXPECT_THROW(mosaic_dems({a, shifted}), InputError);
  Dem coarse = plane_dem(5, 2.0, 356010.0, 5655000.0);
  EXPECT_THROW(mosaic_dems({a, coarse}), InputError);
  Dem other_crs = b;
  other_crs.crs_wkt = crs_to_wkt("EPSG:25833");
  EXPECT_THROW(mosaic_dems({a, other_crs}), InputError);
}

TEST(Dem, GeoTiffRoundTripKeepsGeoreferenceAndNoData) {
  Dem dem = plane_dem(16, 0.5);
  std::vector<float> south_up(dem.z.size());
  for (int r = 0; r < dem.rows; ++r)
    for (int c = 0; c < dem.cols; ++c) south_up[static_cast<std::size_t>(dem.rows - 1 - r) * dem.cols + c] = dem.at(c, r);
  south_up[5] = std::numeric_limits<float>::quiet_NaN();  // south row, column 5
  RasterView view{south_up.data(), dem.cols, dem.rows, dem.x_min, dem.y_min(), 0.5, true};
  const std::string path = temp_path("roundtrip.tif");
  write_geotiff(path, view, "EPSG:25832");
  const Dem back = read_dem(path);
  EXPECT_EQ(back.cols, 16);
  EXPECT_EQ(back.rows, 16);
  EXPECT_DOUBLE_EQ(back.x_min, dem.x_min);
  EXPECT_DOUBLE_EQ(back.y_max, dem.y_max);
  EXPECT_DOUBLE_EQ(back.cell_x, 0.5);
  EXPECT_TRUE(same_horizontal_crs(back.crs_wkt, "EPSG:25832"));
  EXPECT_TRUE(std::isnan(back.at(5, 15)));
  EXPECT_EQ(back.valid_cells(), 255u);
  EXPECT_FLOAT_EQ(back.at(3, 2), dem.at(3, 2));
}

TEST(Dem, LoadChecksCrsAndReprojectsOnlyWhenAsked) {
  // XYZ has no CRS: without --crs it is refused with a message asking for it.
  std::mt19937 rng(5);
  const std::string xyz = temp_path("nocrs.xyz");
  std::ofstream(xyz) << xyz_text(plane_dem(6, 1.0), rng);
  try {
    load_dem({xyz}, "");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), xyz);
    EXPECT_NE(e.message().find("--crs"), std::string::npos) << e.what();
  }
  const Dem with_crs = load_dem({xyz}, "EPSG:25832");
  EXPECT_TRUE(same_horizontal_crs(with_crs.crs_wkt, "EPSG:25832"));

  // The NRW grid is in EPSG:25832; a model in EPSG:25833 is a mismatch ...
  EXPECT_THROW(load_dem({kAsc}, "EPSG:25833"), InputError);
  EXPECT_NO_THROW(load_dem({kAsc}, "EPSG:25832"));
  // ... unless reprojection is asked for.
  DemConfig cfg;
  cfg.reproject = true;
  const Dem orig = read_dem(kAsc);
  const Dem warped = load_dem({kAsc}, "EPSG:25833", cfg);
  EXPECT_TRUE(same_horizontal_crs(warped.crs_wkt, "EPSG:25833"));
  EXPECT_NEAR(warped.cell_x, 20.0, 1e-9);
  // Zone 33 eastings of a zone-32 tile at 6.4° E are far west of 500 km.
  EXPECT_LT(warped.x_max(), 0.0);
  EXPECT_GT(warped.valid_cells(), 2000u);
  double sum_o = 0.0, sum_w = 0.0;
  std::size_t n_o = 0, n_w = 0;
  for (float v : orig.z)
    if (!std::isnan(v)) sum_o += v, ++n_o;
  for (float v : warped.z)
    if (!std::isnan(v)) sum_w += v, ++n_w;
  EXPECT_NEAR(sum_w / n_w, sum_o / n_o, 0.5);
}

}  // namespace
}  // namespace georeg::model
