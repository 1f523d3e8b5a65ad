#pragma once
// Digital elevation model: reading (GeoTIFF / ESRI ASCII grid / anything GDAL
// opens, and XYZ point lists), mosaicking, hole filling and NoData-aware
// bilinear interpolation ([P] III-A: "we bi-linearly interpolate the DEM").
//
// Grid convention: heights are cell-centre values. Cell (col, row) covers
// [x_min + col·cell_x, x_min + (col+1)·cell_x] × [y_max − (row+1)·cell_y,
// y_max − row·cell_y] in the world CRS; row 0 is the northern row. NoData is
// NaN in memory and is never turned into a height (in particular never 0).
#include <cstddef>
#include <string>
#include <vector>

namespace georeg::model {

struct DemConfig {
  /// NoData regions whose bounding box is at most this many cells wide and
  /// high, and which do not touch the grid border, are filled by linear
  /// interpolation along their row and column; larger ones stay NoData and
  /// are reported (DemHoles).
  int max_hole_fill_cells = 5;
  /// Warp a DEM whose CRS differs from the model's into the model CRS (GDAL
  /// warp, bilinear). Off by default: a CRS mismatch is then an InputError.
  bool reproject = false;
  /// Cell size of a reprojected DEM [m]; 0 = keep the source cell size (source
  /// in a projected CRS) or GDAL's suggestion (geographic source).
  double reproject_cell_m = 0.0;
  /// Height that marks a missing point in XYZ files (in addition to nan).
  double xyz_nodata = -9999.0;
  /// XYZ: a point may be this fraction of a cell off the inferred grid.
  double grid_tolerance = 0.01;
  /// Refuse DEM grids (also mosaics) with more cells than this (memory guard).
  double max_cells = 4.0e8;
};

template <class V>
void describe(V& v, DemConfig& c) {
  v.field("max_hole_fill_cells", c.max_hole_fill_cells,
          "NoData holes up to this many cells wide/high (not touching the border) are filled by "
          "row/column linear interpolation; larger holes stay empty and are reported")
      .range(0, 1000);
  v.field("reproject", c.reproject,
          "warp a DEM in another CRS into the model CRS (GDAL warp, bilinear) instead of refusing it");
  v.field("reproject_cell_m", c.reproject_cell_m,
          "cell size of a reprojected DEM [m]; 0 = source cell size (projected source) or GDAL's choice")
      .range(0.0, 1.0e4);
  v.field("xyz_nodata", c.xyz_nodata, "height value that marks a missing point in XYZ DEM files");
  v.field("grid_tolerance", c.grid_tolerance,
          "XYZ: allowed offset of a point from the inferred regular grid [fraction of a cell]")
      .range(0.0, 0.5);
  v.field("max_cells", c.max_cells, "refuse DEM grids or mosaics with more cells than this")
      .range(1.0, 1.0e10);
}

/// NoData regions of a DEM after hole filling.
struct DemHoles {
  std::size_t filled_holes = 0;  ///< regions filled by interpolation
  std::size_t filled_cells = 0;
  std::size_t open_holes = 0;    ///< regions left NoData (too large or touching the border)
  std::size_t open_cells = 0;
  double open_area_m2 = 0.0;
};

/// A north-up DEM grid in the world CRS.
struct Dem {
  std::string source;   ///< file name(s) it came from
  std::string crs_wkt;  ///< horizontal CRS (WKT); empty when the file declared none
  double x_min = 0.0;   ///< west edge of column 0 [world m]
  double y_max = 0.0;   ///< north edge of row 0 [world m]
  double cell_x = 1.0, cell_y = 1.0;  ///< cell size [m], > 0
  int cols = 0, rows = 0;
  std::vector<float> z;  ///< rows·cols heights, row-major, row 0 = north; NaN = NoData
  DemHoles holes;        ///< filled by fill_dem_holes()
  std::size_t duplicate_points = 0;  ///< XYZ: repeated (x, y); the first one is kept

  bool empty() const { return cols <= 0 || rows <= 0; }
  double x_max() const { return x_min + cols * cell_x; }
  double y_min() const { return y_max - rows * cell_y; }
  double center_x(int col) const { return x_min + (col + 0.5) * cell_x; }
  double center_y(int row) const { return y_max - (row + 0.5) * cell_y; }
  float at(int col, int row) const {
    return z[static_cast<std::size_t>(row) * static_cast<std::size_t>(cols) + static_cast<std::size_t>(col)];
  }
  float& at(int col, int row) {
    return z[static_cast<std::size_t>(row) * static_cast<std::size_t>(cols) + static_cast<std::size_t>(col)];
  }
  std::size_t valid_cells() const;

  /// Bilinear interpolation between the four nearest cell centres at world
  /// (x, y) ([P] III-A). NoData-aware: NaN when the cell containing (x, y) is
  /// NoData or (x, y) lies outside the grid; otherwise NoData neighbours are
  /// left out and the weights of the others renormalised. Within half a cell
  /// of the border the edge value is extended (no extrapolation beyond the grid).
  double height_at(double x, double y) const;
};

/// Reads one DEM file. ".xyz" (and any file GDAL identifies as XYZ) is read by
/// read_xyz_dem(); everything else through GDAL (GeoTIFF, ESRI ASCII grid with
/// its .prj, ...). Band 1, north-up geotransform required (south-up is flipped).
/// Holes are not filled here. Throws InputError naming the file.
Dem read_dem(const std::string& path, const DemConfig& config = {});

/// Reads an XYZ point list ("x y z" per line; blanks, tabs, ',' or ';' as
/// separators; one optional header line; '#' comments). Rows may be in any
/// order (ascending, descending, unsorted). The regular grid is inferred (the
/// most frequent spacing of the distinct x and y values); missing points and
/// heights equal to `xyz_nodata` or nan are NoData. The CRS is left empty.
Dem read_xyz_dem(const std::string& path, const DemConfig& config = {});

/// Same for text in memory (tests, fuzzing); `name` is used in errors.
Dem read_xyz_dem_string(const std::string& text, const std::string& name, const DemConfig& config = {});

/// Mosaics tiles of one CRS, equal cell size and aligned grids into one grid
/// covering their union (cells no tile covers are NoData; where tiles overlap
/// the first tile with data wins). Throws InputError naming the offending tile.
Dem mosaic_dems(const std::vector<Dem>& tiles, const DemConfig& config = {});

/// Fills NoData regions of at most `max_hole_cells` × `max_hole_cells` cells
/// (bounding box) that do not touch the border: each cell gets the average of
/// the linear interpolations between the nearest data cells of its row and
/// of its column, weighted by the inverse span (exact on planes). Returns and
/// stores the statistics in dem.holes.
DemHoles fill_dem_holes(Dem& dem, int max_hole_cells);

/// Warps `dem` into `target_crs` (user input: "EPSG:25832", WKT, ...) with
/// GDAL warp, bilinear resampling, NoData kept.
Dem reproject_dem(const Dem& dem, const std::string& target_crs, const DemConfig& config = {});

/// The DEM pipeline: reads every file, gives files without a CRS the world
/// CRS (InputError asking for --crs when `world_crs` is empty too), refuses
/// (or, with config.reproject, warps) files in another CRS, mosaics them and
/// fills small holes. `world_crs` empty: the first file's CRS is the world CRS.
/// The result's crs_wkt is the world CRS.
Dem load_dem(const std::vector<std::string>& paths, const std::string& world_crs,
             const DemConfig& config = {});

}  // namespace georeg::model
