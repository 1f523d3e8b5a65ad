#include "georeg/model/dem.h"

#include <cpl_conv.h>
#include <gdal_priv.h>
#include <gdal_utils.h>
#include <ogr_spatialref.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <sstream>
#include <string_view>

#include "georeg/common/error.h"
#include "georeg/common/log.h"
#include "georeg/model/raster_io.h"

namespace georeg::model {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

struct GdalCloser {
  void operator()(GDALDataset* ds) const { GDALClose(ds); }
};
using GdalPtr = std::unique_ptr<GDALDataset, GdalCloser>;

void check_cell_count(double cols, double rows, const DemConfig& config, const std::string& source,
                      const std::string& what) {
  constexpr double kMaxDim = static_cast<double>(std::numeric_limits<int>::max());
  if (!(cols >= 1.0 && rows >= 1.0 && cols <= kMaxDim && rows <= kMaxDim))
    throw InputError(source, "", what + " would have an unusable size (" + std::to_string(cols) + " x " +
                                     std::to_string(rows) + " cells)");
  if (cols * rows > config.max_cells)
    throw InputError(source, "",
                     what + " would have " + std::to_string(static_cast<long long>(cols)) + " x " +
                         std::to_string(static_cast<long long>(rows)) + " cells, more than dem.max_cells = " +
                         std::to_string(static_cast<long long>(config.max_cells)));
}

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

// ---- XYZ ---------------------------------------------------------------------

bool is_separator(char c) { return c == ' ' || c == '\t' || c == ',' || c == ';' || c == '\r'; }

/// Parses up to 3 numbers from a line; returns how many were read, or -1 when
/// a token is not a number.
int parse_xyz_line(std::string_view line, double out[3], std::string_view* bad_token) {
  int n = 0;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_separator(line[i])) ++i;
    if (i >= line.size()) break;
    std::size_t j = i;
    while (j < line.size() && !is_separator(line[j])) ++j;
    const std::string_view token = line.substr(i, j - i);
    if (n >= 3) {
      *bad_token = token;
      return 4;
    }
    double v = 0.0;
    const char* first = token.data();
    if (!token.empty() && token.front() == '+') ++first;
    const auto r = std::from_chars(first, token.data() + token.size(), v);
    if (r.ec != std::errc() || r.ptr != token.data() + token.size()) {
      *bad_token = token;
      return -1;
    }
    out[n++] = v;
    i = j;
  }
  return n;
}

/// Most frequent spacing between consecutive distinct values (ties: smaller).
double infer_spacing(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  constexpr double kSame = 1e-6;  // values closer than this [m] are one grid line
  std::map<long long, std::size_t> histogram;  // spacing in µm → count
  double prev = values.front();
  constexpr double kMaxMicro = 9.0e18;  // spacings beyond this do not fit the µm histogram key
  for (std::size_t i = 1; i < values.size(); ++i) {
    const double d = values[i] - prev;
    if (d > kSame) {
      if (d * 1e6 < kMaxMicro) histogram[std::llround(d * 1e6)]++;
      prev = values[i];
    }
  }
  if (histogram.empty()) return 0.0;
  auto best = histogram.begin();
  for (auto it = histogram.begin(); it != histogram.end(); ++it)
    if (it->second > best->second) best = it;
  return static_cast<double>(best->first) * 1e-6;
}

// ---- GDAL ----------------------------------------------------------------------

Dem read_gdal_dem(const std::string& path, const DemConfig& config) {
  GDALAllRegister();
  CPLErrorReset();
  GdalPtr ds(static_cast<GDALDataset*>(GDALOpen(path.c_str(), GA_ReadOnly)));
  if (!ds) {
    const std::string why = CPLGetLastErrorMsg();
    throw InputError(path, "", "cannot open as a raster DEM (GeoTIFF, ESRI ASCII grid, ...)" +
                                   (why.empty() ? std::string() : ": " + why));
  }
  if (ds->GetRasterCount() < 1) throw InputError(path, "", "raster has no band; expected one height band");
  if (ds->GetRasterCount() > 1)
    spdlog::warn("{}: {} bands, using band 1 as heights", path, ds->GetRasterCount());
  double gt[6];
  if (ds->GetGeoTransform(gt) != CE_None)
    throw InputError(path, InputError::field("geotransform"),
                     "no geotransform; expected a georeferenced DEM (GeoTIFF tags or ASCII grid header)");
  if (gt[2] != 0.0 || gt[4] != 0.0)
    throw InputError(path, InputError::field("geotransform"),
                     "rotated/sheared geotransform is not supported; expected a north-up grid");
  if (!(gt[1] > 0.0) || gt[5] == 0.0 || !std::isfinite(gt[0]) || !std::isfinite(gt[3]))
    throw InputError(path, InputError::field("geotransform"),
                     "invalid pixel size (" + std::to_string(gt[1]) + ", " + std::to_string(gt[5]) +
                         "); expected a positive cell width and a non-zero height");
  Dem dem;
  dem.source = path;
  dem.cols = ds->GetRasterXSize();
  dem.rows = ds->GetRasterYSize();
  check_cell_count(dem.cols, dem.rows, config, path, "the DEM");
  dem.cell_x = gt[1];
  dem.cell_y = std::abs(gt[5]);
  dem.x_min = gt[0];
  dem.y_max = gt[5] < 0.0 ? gt[3] : gt[3] + dem.rows * gt[5];
  if (const OGRSpatialReference* srs = ds->GetSpatialRef()) {
    OGRSpatialReference h(*srs);
    if (h.IsCompound()) h.StripVertical();
    char* wkt = nullptr;
    if (h.exportToWkt(&wkt) == OGRERR_NONE && wkt) dem.crs_wkt = wkt;
    CPLFree(wkt);
  }
  GDALRasterBand* band = ds->GetRasterBand(1);
  int has_nodata = 0;
  const double nodata = band->GetNoDataValue(&has_nodata);
  int has_scale = 0, has_offset = 0;
  const double scale = band->GetScale(&has_scale);
  const double offset = band->GetOffset(&has_offset);
  dem.z.resize(static_cast<std::size_t>(dem.cols) * static_cast<std::size_t>(dem.rows));
  std::vector<double> row(static_cast<std::size_t>(dem.cols));
  for (int r = 0; r < dem.rows; ++r) {
    if (band->RasterIO(GF_Read, 0, r, dem.cols, 1, row.data(), dem.cols, 1, GDT_Float64, 0, 0) != CE_None)
      throw InputError(path, "row " + std::to_string(r), std::string("cannot read: ") + CPLGetLastErrorMsg());
    const int out_row = gt[5] < 0.0 ? r : dem.rows - 1 - r;  // south-up rasters are flipped
    for (int c = 0; c < dem.cols; ++c) {
      double v = row[static_cast<std::size_t>(c)];
      if (has_nodata && (v == nodata || (std::isnan(nodata) && std::isnan(v)))) {
        dem.at(c, out_row) = kNaN;
        continue;
      }
      if (has_scale) v *= scale;
      if (has_offset) v += offset;
      dem.at(c, out_row) = std::isfinite(v) ? static_cast<float>(v) : kNaN;
    }
  }
  return dem;
}

GdalPtr to_mem_dataset(const Dem& dem) {
  GDALAllRegister();
  GDALDriver* mem = GetGDALDriverManager()->GetDriverByName("MEM");
  GdalPtr ds(mem->Create("", dem.cols, dem.rows, 1, GDT_Float32, nullptr));
  double gt[6] = {dem.x_min, dem.cell_x, 0.0, dem.y_max, 0.0, -dem.cell_y};
  ds->SetGeoTransform(gt);
  if (!dem.crs_wkt.empty()) {
    OGRSpatialReference srs;
    srs.importFromWkt(dem.crs_wkt.c_str());
    ds->SetSpatialRef(&srs);
  }
  GDALRasterBand* band = ds->GetRasterBand(1);
  band->SetNoDataValue(std::numeric_limits<double>::quiet_NaN());
  if (band->RasterIO(GF_Write, 0, 0, dem.cols, dem.rows, const_cast<float*>(dem.z.data()), dem.cols, dem.rows,
                     GDT_Float32, 0, 0) != CE_None)
    throw std::runtime_error("GDAL MEM write failed: " + std::string(CPLGetLastErrorMsg()));
  return ds;
}

bool is_geographic(const std::string& wkt) {
  OGRSpatialReference srs;
  return srs.importFromWkt(wkt.c_str()) == OGRERR_NONE && srs.IsGeographic();
}

}  // namespace

// ---- Dem -------------------------------------------------------------------------

std::size_t Dem::valid_cells() const {
  return static_cast<std::size_t>(std::count_if(z.begin(), z.end(), [](float v) { return !std::isnan(v); }));
}

double Dem::height_at(double x, double y) const {
  if (empty()) return std::numeric_limits<double>::quiet_NaN();
  // Continuous indices of the cell centres ([P] III-A bilinear interpolation).
  const double fc = (x - x_min) / cell_x - 0.5;
  const double fr = (y_max - y) / cell_y - 0.5;
  if (!(fc >= -0.5 && fc <= cols - 0.5 && fr >= -0.5 && fr <= rows - 0.5))
    return std::numeric_limits<double>::quiet_NaN();
  const int nc = std::clamp(static_cast<int>(std::floor(fc + 0.5)), 0, cols - 1);
  const int nr = std::clamp(static_cast<int>(std::floor(fr + 0.5)), 0, rows - 1);
  if (std::isnan(at(nc, nr))) return std::numeric_limits<double>::quiet_NaN();
  const int c0 = static_cast<int>(std::floor(fc));
  const int r0 = static_cast<int>(std::floor(fr));
  const double tc = fc - c0, tr = fr - r0;
  double sum = 0.0, wsum = 0.0;
  for (int dr = 0; dr <= 1; ++dr) {
    for (int dc = 0; dc <= 1; ++dc) {
      const double w = (dc ? tc : 1.0 - tc) * (dr ? tr : 1.0 - tr);
      if (w <= 0.0) continue;
      const int c = std::clamp(c0 + dc, 0, cols - 1);
      const int r = std::clamp(r0 + dr, 0, rows - 1);
      const float v = at(c, r);
      if (std::isnan(v)) continue;
      sum += w * v;
      wsum += w;
    }
  }
  return wsum > 0.0 ? sum / wsum : static_cast<double>(at(nc, nr));
}

// ---- reading -------------------------------------------------------------------------

Dem read_xyz_dem_string(const std::string& text, const std::string& name, const DemConfig& config) {
  std::vector<double> xs, ys;
  std::vector<float> zs;
  std::vector<std::uint32_t> line_of;
  std::size_t line_no = 0, pos = 0;
  bool seen_data_or_header = false;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    const std::string_view line(text.data() + pos, end - pos);
    pos = end + 1;
    ++line_no;
    std::size_t first = 0;
    while (first < line.size() && is_separator(line[first])) ++first;
    if (first == line.size() || line[first] == '#') continue;
    double v[3];
    std::string_view bad;
    const int n = parse_xyz_line(line, v, &bad);
    if (n == -1 && !seen_data_or_header) {  // one header line such as "x y z"
      seen_data_or_header = true;
      continue;
    }
    seen_data_or_header = true;
    if (n != 3) {
      const std::string got = n == -1 ? "'" + std::string(bad) + "' is not a number"
                              : n == 4 ? "more than 3 values"
                                       : std::to_string(n) + " value(s)";
      throw InputError(name, InputError::line(line_no), "expected 3 numbers 'x y z', got " + got);
    }
    if (!std::isfinite(v[0]) || !std::isfinite(v[1]))
      throw InputError(name, InputError::line(line_no), "x and y must be finite numbers");
    xs.push_back(v[0]);
    ys.push_back(v[1]);
    const bool nodata = !std::isfinite(v[2]) || v[2] == config.xyz_nodata;
    if (!nodata && std::abs(v[2]) > std::numeric_limits<float>::max())
      throw InputError(name, InputError::line(line_no), "height " + std::to_string(v[2]) + " is out of range");
    zs.push_back(nodata ? kNaN : static_cast<float>(v[2]));
    line_of.push_back(static_cast<std::uint32_t>(line_no));
  }
  if (xs.empty()) throw InputError(name, "", "no points; expected lines 'x y z'");
  double dx = infer_spacing(xs);
  double dy = infer_spacing(ys);
  if (dx == 0.0 && dy == 0.0)
    throw InputError(name, "", "all points have the same (x, y); cannot infer the grid spacing");
  if (dx == 0.0) dx = dy;  // a single column or row: assume square cells
  if (dy == 0.0) dy = dx;
  const auto [xmin_it, xmax_it] = std::minmax_element(xs.begin(), xs.end());
  const auto [ymin_it, ymax_it] = std::minmax_element(ys.begin(), ys.end());
  const double x0 = *xmin_it, y1 = *ymax_it;
  const double cols_d = std::round((*xmax_it - x0) / dx) + 1.0;
  const double rows_d = std::round((y1 - *ymin_it) / dy) + 1.0;
  check_cell_count(cols_d, rows_d, config, name, "the XYZ grid (spacing " + std::to_string(dx) + " m)");
  Dem dem;
  dem.source = name;
  dem.cell_x = dx;
  dem.cell_y = dy;
  dem.cols = static_cast<int>(cols_d);
  dem.rows = static_cast<int>(rows_d);
  dem.x_min = x0 - 0.5 * dx;  // points are cell centres
  dem.y_max = y1 + 0.5 * dy;
  dem.z.assign(static_cast<std::size_t>(dem.cols) * static_cast<std::size_t>(dem.rows), kNaN);
  std::vector<std::uint8_t> seen(dem.z.size(), 0);
  for (std::size_t i = 0; i < xs.size(); ++i) {
    const double fc = (xs[i] - x0) / dx, fr = (y1 - ys[i]) / dy;
    const double c = std::round(fc), r = std::round(fr);
    if (std::abs(fc - c) > config.grid_tolerance || std::abs(fr - r) > config.grid_tolerance) {
      std::ostringstream msg;
      msg.precision(12);
      msg << "point (" << xs[i] << ", " << ys[i] << ") is off the regular grid inferred from the file (spacing "
          << dx << " x " << dy << " m, first centre " << x0 << ", " << y1 << "); expected a gridded DEM";
      throw InputError(name, InputError::line(line_of[i]), msg.str());
    }
    const std::size_t k = static_cast<std::size_t>(r) * static_cast<std::size_t>(dem.cols) + static_cast<std::size_t>(c);
    if (seen[k]) {
      ++dem.duplicate_points;
      continue;
    }
    seen[k] = 1;
    dem.z[k] = zs[i];
  }
  if (dem.duplicate_points > 0)
    spdlog::warn("{}: {} duplicate (x, y) points, kept the first of each", name, dem.duplicate_points);
  return dem;
}

Dem read_xyz_dem(const std::string& path, const DemConfig& config) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open the XYZ DEM file");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return read_xyz_dem_string(buffer.str(), path, config);
}

Dem read_dem(const std::string& path, const DemConfig& config) {
  if (!std::filesystem::exists(path)) throw InputError(path, "", "DEM file does not exist");
  const std::string ext = lower_extension(path);
  if (ext == ".xyz") return read_xyz_dem(path, config);
  GDALAllRegister();
  if (GDALDriverH drv = GDALIdentifyDriver(path.c_str(), nullptr)) {
    if (std::string(GDALGetDriverShortName(drv)) == "XYZ") return read_xyz_dem(path, config);
  }
  return read_gdal_dem(path, config);
}

// ---- mosaic ----------------------------------------------------------------------------

Dem mosaic_dems(const std::vector<Dem>& tiles, const DemConfig& config) {
  if (tiles.empty()) return {};
  if (tiles.size() == 1) return tiles.front();
  const Dem& ref = tiles.front();
  double x_min = ref.x_min, x_max = ref.x_max(), y_min = ref.y_min(), y_max = ref.y_max;
  std::string sources = ref.source;
  for (std::size_t i = 1; i < tiles.size(); ++i) {
    const Dem& t = tiles[i];
    if (!same_horizontal_crs(t.crs_wkt, ref.crs_wkt))
      throw InputError(t.source, "", "CRS " + crs_display_name(t.crs_wkt) + " differs from " +
                                         crs_display_name(ref.crs_wkt) + " of " + ref.source +
                                         "; every DEM tile must be in one CRS");
    if (std::abs(t.cell_x - ref.cell_x) > 1e-6 * ref.cell_x || std::abs(t.cell_y - ref.cell_y) > 1e-6 * ref.cell_y)
      throw InputError(t.source, "", "cell size " + std::to_string(t.cell_x) + " x " + std::to_string(t.cell_y) +
                                         " m differs from " + std::to_string(ref.cell_x) + " x " +
                                         std::to_string(ref.cell_y) + " m of " + ref.source +
                                         "; mosaicked tiles must share one resolution");
    const double oc = (t.x_min - ref.x_min) / ref.cell_x, orow = (ref.y_max - t.y_max) / ref.cell_y;
    if (std::abs(oc - std::round(oc)) > config.grid_tolerance || std::abs(orow - std::round(orow)) > config.grid_tolerance)
      throw InputError(t.source, "", "grid is not aligned with the grid of " + ref.source +
                                         " (offset not a whole number of cells); expected tiles of one grid");
    x_min = std::min(x_min, t.x_min);
    x_max = std::max(x_max, t.x_max());
    y_min = std::min(y_min, t.y_min());
    y_max = std::max(y_max, t.y_max);
    sources += " + " + t.source;
  }
  Dem out;
  out.source = sources;
  out.crs_wkt = ref.crs_wkt;
  out.cell_x = ref.cell_x;
  out.cell_y = ref.cell_y;
  out.x_min = x_min;
  out.y_max = y_max;
  const double cols_d = std::round((x_max - x_min) / ref.cell_x), rows_d = std::round((y_max - y_min) / ref.cell_y);
  check_cell_count(cols_d, rows_d, config, sources, "the DEM mosaic");
  out.cols = static_cast<int>(cols_d);
  out.rows = static_cast<int>(rows_d);
  out.z.assign(static_cast<std::size_t>(out.cols) * static_cast<std::size_t>(out.rows), kNaN);
  for (const Dem& t : tiles) {
    out.duplicate_points += t.duplicate_points;
    const int c_off = static_cast<int>(std::round((t.x_min - x_min) / out.cell_x));
    const int r_off = static_cast<int>(std::round((y_max - t.y_max) / out.cell_y));
    for (int r = 0; r < t.rows; ++r)
      for (int c = 0; c < t.cols; ++c) {
        float& dst = out.at(c + c_off, r + r_off);
        const float v = t.at(c, r);
        if (std::isnan(dst) && !std::isnan(v)) dst = v;  // first tile with data wins
      }
  }
  return out;
}

// ---- hole filling --------------------------------------------------------------------------

DemHoles fill_dem_holes(Dem& dem, int max_hole_cells) {
  DemHoles stats;
  if (dem.empty()) {
    dem.holes = stats;
    return stats;
  }
  const std::size_t n = dem.z.size();
  std::vector<std::int32_t> comp(n, -1);
  std::vector<std::int32_t> stack, cells;
  std::vector<std::pair<std::size_t, float>> fills;
  std::int32_t next = 0;
  const auto idx = [&](int c, int r) { return static_cast<std::size_t>(r) * dem.cols + c; };
  for (int r0 = 0; r0 < dem.rows; ++r0) {
    for (int c0 = 0; c0 < dem.cols; ++c0) {
      if (!std::isnan(dem.at(c0, r0)) || comp[idx(c0, r0)] >= 0) continue;
      // Flood fill one 4-connected NoData region.
      const std::int32_t id = next++;
      cells.clear();
      stack.assign(1, static_cast<std::int32_t>(idx(c0, r0)));
      comp[idx(c0, r0)] = id;
      int cmin = c0, cmax = c0, rmin = r0, rmax = r0;
      while (!stack.empty()) {
        const std::int32_t k = stack.back();
        stack.pop_back();
        cells.push_back(k);
        const int c = k % dem.cols, r = k / dem.cols;
        cmin = std::min(cmin, c), cmax = std::max(cmax, c), rmin = std::min(rmin, r), rmax = std::max(rmax, r);
        const int nb[4][2] = {{c - 1, r}, {c + 1, r}, {c, r - 1}, {c, r + 1}};
        for (const auto& q : nb) {
          if (q[0] < 0 || q[0] >= dem.cols || q[1] < 0 || q[1] >= dem.rows) continue;
          const std::size_t kq = idx(q[0], q[1]);
          if (comp[kq] < 0 && std::isnan(dem.z[kq])) {
            comp[kq] = id;
            stack.push_back(static_cast<std::int32_t>(kq));
          }
        }
      }
      const bool touches_border = cmin == 0 || rmin == 0 || cmax == dem.cols - 1 || rmax == dem.rows - 1;
      const bool small = cmax - cmin + 1 <= max_hole_cells && rmax - rmin + 1 <= max_hole_cells;
      if (touches_border || !small) {
        ++stats.open_holes;
        stats.open_cells += cells.size();
        continue;
      }
      // Enclosed and small: the first cell outside the region along a row or a
      // column is a data cell (a NoData neighbour would belong to the region).
      fills.clear();
      for (const std::int32_t k : cells) {
        const int c = k % dem.cols, r = k / dem.cols;
        int cl = c, cr = c, ru = r, rd = r;
        while (comp[idx(cl, r)] == id) --cl;
        while (comp[idx(cr, r)] == id) ++cr;
        while (comp[idx(c, ru)] == id) --ru;
        while (comp[idx(c, rd)] == id) ++rd;
        const double tr = static_cast<double>(c - cl) / (cr - cl);
        const double row_value = (1.0 - tr) * dem.at(cl, r) + tr * dem.at(cr, r);
        const double tc = static_cast<double>(r - ru) / (rd - ru);
        const double col_value = (1.0 - tc) * dem.at(c, ru) + tc * dem.at(c, rd);
        const double w_row = 1.0 / (cr - cl), w_col = 1.0 / (rd - ru);
        fills.emplace_back(static_cast<std::size_t>(k),
                           static_cast<float>((w_row * row_value + w_col * col_value) / (w_row + w_col)));
      }
      for (const auto& [k, v] : fills) dem.z[k] = v;
      ++stats.filled_holes;
      stats.filled_cells += cells.size();
    }
  }
  stats.open_area_m2 = static_cast<double>(stats.open_cells) * dem.cell_x * dem.cell_y;
  dem.holes = stats;
  return stats;
}

// ---- reprojection ------------------------------------------------------------------------------

Dem reproject_dem(const Dem& dem, const std::string& target_crs, const DemConfig& config) {
  if (dem.crs_wkt.empty()) throw InputError(dem.source, "", "has no CRS; cannot reproject it");
  const std::string target_wkt = crs_to_wkt(target_crs);
  GdalPtr src = to_mem_dataset(dem);
  std::vector<std::string> args = {"-of", "MEM", "-t_srs", target_wkt, "-r", "bilinear",
                                   "-srcnodata", "nan", "-dstnodata", "nan"};
  double cell = config.reproject_cell_m;
  if (cell <= 0.0 && !is_geographic(dem.crs_wkt)) cell = std::min(dem.cell_x, dem.cell_y);
  if (cell > 0.0) {
    args.insert(args.end(), {"-tr", std::to_string(cell), std::to_string(cell), "-tap"});
  }
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  GDALWarpAppOptions* opts = GDALWarpAppOptionsNew(argv.data(), nullptr);
  GDALDatasetH src_h = GDALDataset::ToHandle(src.get());
  int usage_error = 0;
  CPLErrorReset();
  GdalPtr dst(GDALDataset::FromHandle(GDALWarp("", nullptr, 1, &src_h, opts, &usage_error)));
  GDALWarpAppOptionsFree(opts);
  if (!dst)
    throw InputError(dem.source, "", "reprojection to " + crs_display_name(target_crs) +
                                         " failed: " + CPLGetLastErrorMsg());
  double gt[6];
  dst->GetGeoTransform(gt);
  Dem out;
  out.source = dem.source + " (reprojected)";
  out.crs_wkt = target_wkt;
  out.cols = dst->GetRasterXSize();
  out.rows = dst->GetRasterYSize();
  check_cell_count(out.cols, out.rows, config, dem.source, "the reprojected DEM");
  out.x_min = gt[0];
  out.y_max = gt[3];
  out.cell_x = gt[1];
  out.cell_y = -gt[5];
  out.duplicate_points = dem.duplicate_points;
  out.z.resize(static_cast<std::size_t>(out.cols) * static_cast<std::size_t>(out.rows));
  if (dst->GetRasterBand(1)->RasterIO(GF_Read, 0, 0, out.cols, out.rows, out.z.data(), out.cols, out.rows,
                                      GDT_Float32, 0, 0) != CE_None)
    throw InputError(dem.source, "", std::string("reading the reprojected DEM failed: ") + CPLGetLastErrorMsg());
  return out;
}

// ---- pipeline ------------------------------------------------------------------------------------

Dem load_dem(const std::vector<std::string>& paths, const std::string& world_crs, const DemConfig& config) {
  if (paths.empty()) return {};
  std::string world_wkt = world_crs.empty() ? std::string() : crs_to_wkt(world_crs, "--crs");
  std::vector<Dem> tiles;
  tiles.reserve(paths.size());
  for (const std::string& path : paths) {
    Dem t = read_dem(path, config);
    if (t.crs_wkt.empty()) {
      if (world_wkt.empty())
        throw InputError(path, "", "the DEM declares no CRS (no GeoTIFF keys / .prj) and none was given; "
                                   "pass --crs EPSG:NNNN");
      t.crs_wkt = world_wkt;
    } else if (world_wkt.empty()) {
      world_wkt = t.crs_wkt;
    } else if (!same_horizontal_crs(t.crs_wkt, world_wkt)) {
      if (!config.reproject)
        throw InputError(path, "", "DEM CRS " + crs_display_name(t.crs_wkt) + " differs from the model CRS " +
                                       crs_display_name(world_wkt) +
                                       "; reproject the DEM or ask for it (dem.reproject: true, --reproject-dem)");
      spdlog::info("{}: reprojecting from {} to {}", path, crs_display_name(t.crs_wkt), crs_display_name(world_wkt));
      t = reproject_dem(t, world_wkt, config);
    }
    t.crs_wkt = world_wkt;
    spdlog::debug("DEM {}: {} x {} cells of {} x {} m, {} with data", path, t.cols, t.rows, t.cell_x, t.cell_y,
                  t.valid_cells());
    tiles.push_back(std::move(t));
  }
  Dem dem = mosaic_dems(tiles, config);
  tiles.clear();
  const DemHoles holes = fill_dem_holes(dem, config.max_hole_fill_cells);
  if (holes.filled_holes > 0 || holes.open_holes > 0)
    spdlog::info("DEM {}: filled {} holes ({} cells); {} NoData regions left ({} cells, {:.1f} m^2)", dem.source,
                 holes.filled_holes, holes.filled_cells, holes.open_holes, holes.open_cells, holes.open_area_m2);
  return dem;
}

}  // namespace georeg::model
