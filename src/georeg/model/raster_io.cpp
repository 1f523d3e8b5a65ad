#include "georeg/model/raster_io.h"

#include <cpl_conv.h>
#include <cpl_string.h>
#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <stdexcept>
#include <vector>

#include "georeg/common/error.h"

namespace georeg::model {
namespace {

bool import_crs(OGRSpatialReference& srs, const std::string& crs) {
  if (crs.empty()) return false;
  if (srs.SetFromUserInput(crs.c_str(), OGRSpatialReference::SET_FROM_USER_INPUT_LIMITATIONS_get()) != OGRERR_NONE)
    return false;
  if (srs.IsCompound()) srs.StripVertical();
  srs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  return true;
}

std::string export_wkt(const OGRSpatialReference& srs) {
  char* wkt = nullptr;
  std::string out;
  if (srs.exportToWkt(&wkt) == OGRERR_NONE && wkt) out = wkt;
  CPLFree(wkt);
  return out;
}

// ---- colour scale ---------------------------------------------------------------

// Control points of the preview colour scale (dark blue → teal → green → yellow),
// a perceptually ordered ramp similar in spirit to viridis.
constexpr std::array<std::array<double, 3>, 6> kRamp = {{
    {0.18, 0.05, 0.33},
    {0.23, 0.27, 0.55},
    {0.16, 0.48, 0.56},
    {0.13, 0.66, 0.51},
    {0.48, 0.82, 0.32},
    {0.99, 0.91, 0.15},
}};

// ---- a 5x7 bitmap font for the legend -------------------------------------------

struct Glyph {
  char c;
  std::array<unsigned char, 7> rows;  // 5 bits per row, MSB = left
};
constexpr Glyph kFont[] = {
    {'0', {0x0E, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0E}}, {'1', {0x04, 0x0C, 0x04, 0x04, 0x04, 0x04, 0x0E}},
    {'2', {0x0E, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1F}}, {'3', {0x1F, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0E}},
    {'4', {0x02, 0x06, 0x0A, 0x12, 0x1F, 0x02, 0x02}}, {'5', {0x1F, 0x10, 0x1E, 0x01, 0x01, 0x11, 0x0E}},
    {'6', {0x06, 0x08, 0x10, 0x1E, 0x11, 0x11, 0x0E}}, {'7', {0x1F, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08}},
    {'8', {0x0E, 0x11, 0x11, 0x0E, 0x11, 0x11, 0x0E}}, {'9', {0x0E, 0x11, 0x11, 0x0F, 0x01, 0x02, 0x0C}},
    {'.', {0x00, 0x00, 0x00, 0x00, 0x00, 0x0C, 0x0C}}, {'-', {0x00, 0x00, 0x00, 0x1F, 0x00, 0x00, 0x00}},
    {'m', {0x00, 0x00, 0x1A, 0x15, 0x15, 0x11, 0x11}}, {' ', {0, 0, 0, 0, 0, 0, 0}},
};

const Glyph* glyph(char c) {
  for (const Glyph& g : kFont)
    if (g.c == c) return &g;
  return nullptr;
}

class Image {
 public:
  Image(int w, int h) : w_(w), h_(h), px_(static_cast<std::size_t>(w) * h * 4, 0) {}
  void set(int x, int y, Rgb c, unsigned char a = 255) {
    if (x < 0 || y < 0 || x >= w_ || y >= h_) return;
    unsigned char* p = &px_[(static_cast<std::size_t>(y) * w_ + x) * 4];
    p[0] = c.r, p[1] = c.g, p[2] = c.b, p[3] = a;
  }
  void fill(int x0, int y0, int x1, int y1, Rgb c) {
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) set(x, y, c);
  }
  /// Draws text with its top-left corner at (x, y); returns the width drawn.
  int text(int x, int y, const std::string& s, int scale, Rgb c) {
    int cx = x;
    for (char ch : s) {
      if (const Glyph* g = glyph(ch)) {
        for (int r = 0; r < 7; ++r)
          for (int b = 0; b < 5; ++b)
            if (g->rows[static_cast<std::size_t>(r)] & (0x10 >> b)) fill(cx + b * scale, y + r * scale, cx + (b + 1) * scale, y + (r + 1) * scale, c);
      }
      cx += 6 * scale;
    }
    return cx - x;
  }
  int width() const { return w_; }
  int height() const { return h_; }
  const unsigned char* row(int y) const { return &px_[static_cast<std::size_t>(y) * w_ * 4]; }

 private:
  int w_, h_;
  std::vector<unsigned char> px_;
};

std::string format_height(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f m", v);
  return buf;
}

void write_png(const std::string& path, const Image& img) {
  // GDAL's PNG driver (CreateCopy from an RGBA MEM dataset); no .aux.xml side file.
  GDALAllRegister();
  GDALDriver* mem = GetGDALDriverManager()->GetDriverByName("MEM");
  GDALDriver* png = GetGDALDriverManager()->GetDriverByName("PNG");
  if (!mem || !png) throw std::runtime_error("GDAL lacks the MEM or PNG driver");
  GDALDataset* ds = mem->Create("", img.width(), img.height(), 4, GDT_Byte, nullptr);
  if (!ds) throw std::runtime_error("GDAL MEM dataset creation failed");
  const CPLErr err = ds->RasterIO(GF_Write, 0, 0, img.width(), img.height(), const_cast<unsigned char*>(img.row(0)),
                                  img.width(), img.height(), GDT_Byte, 4, nullptr, 4, 4 * img.width(), 1);
  if (err != CE_None) {
    GDALClose(ds);
    throw std::runtime_error("GDAL MEM write failed");
  }
  ds->GetRasterBand(4)->SetColorInterpretation(GCI_AlphaBand);
  const char* const opts[] = {"WORLDFILE=NO", nullptr};
  CPLSetThreadLocalConfigOption("GDAL_PAM_ENABLED", "NO");
  GDALDataset* out = png->CreateCopy(path.c_str(), ds, FALSE, const_cast<char**>(opts), nullptr, nullptr);
  CPLSetThreadLocalConfigOption("GDAL_PAM_ENABLED", nullptr);
  GDALClose(ds);
  if (!out) throw std::runtime_error("cannot write " + path + ": " + CPLGetLastErrorMsg());
  GDALClose(out);
}

}  // namespace

// ---- CRS -------------------------------------------------------------------------

std::string crs_to_wkt(const std::string& crs, const std::string& source) {
  OGRSpatialReference srs;
  if (!import_crs(srs, crs))
    throw InputError(source, InputError::field("crs"),
                     "'" + crs + "' is not a CRS GDAL knows; expected e.g. EPSG:25832, a WKT or a PROJ string");
  return export_wkt(srs);
}

bool same_horizontal_crs(const std::string& a, const std::string& b) {
  if (a.empty() || b.empty()) return a.empty() && b.empty();
  if (a == b) return true;
  OGRSpatialReference sa, sb;
  if (!import_crs(sa, a) || !import_crs(sb, b)) return false;
  const char* const opts[] = {"IGNORE_DATA_AXIS_TO_SRS_AXIS_MAPPING=YES",
                              "CRITERION=EQUIVALENT_EXCEPT_AXIS_ORDER_GEOGCRS", nullptr};
  return sa.IsSame(&sb, opts) != 0;
}

std::string crs_display_name(const std::string& crs) {
  if (crs.empty()) return "(none)";
  OGRSpatialReference srs;
  if (!import_crs(srs, crs)) return "'" + crs + "'";
  std::string name = srs.GetName() ? srs.GetName() : "unnamed CRS";
  const char* auth = srs.GetAuthorityName(nullptr);
  const char* code = srs.GetAuthorityCode(nullptr);
  if (!(auth && code)) {
    int n = 0;
    int* confidence = nullptr;
    OGRSpatialReferenceH* matches = srs.FindMatches(nullptr, &n, &confidence);
    if (n > 0 && confidence[0] >= 70) {
      const OGRSpatialReference* m = OGRSpatialReference::FromHandle(matches[0]);
      if (m->GetAuthorityName(nullptr) && m->GetAuthorityCode(nullptr))
        name += std::string(" (") + m->GetAuthorityName(nullptr) + ":" + m->GetAuthorityCode(nullptr) + ")";
    }
    OSRFreeSRSArray(matches);
    CPLFree(confidence);
    return name;
  }
  return name + " (" + auth + ":" + code + ")";
}

// ---- GeoTIFF --------------------------------------------------------------------------

void write_geotiff(const std::string& path, const RasterView& raster, const std::string& crs,
                   const GeoTiffConfig& config) {
  if (raster.cols <= 0 || raster.rows <= 0) throw std::invalid_argument("write_geotiff: empty raster");
  GDALAllRegister();
  GDALDriver* drv = GetGDALDriverManager()->GetDriverByName("GTiff");
  if (!drv) throw std::runtime_error("GDAL has no GTiff driver");
  CPLStringList opts;
  opts.SetNameValue("COMPRESS", config.compression.c_str());
  if (config.compression != "NONE") opts.SetNameValue("PREDICTOR", "3");  // floating-point predictor
  opts.SetNameValue("TILED", "YES");
  opts.SetNameValue("BIGTIFF", "IF_SAFER");
  GDALDataset* ds = drv->Create(path.c_str(), raster.cols, raster.rows, 1, GDT_Float32, opts.List());
  if (!ds) throw std::runtime_error("cannot create " + path + ": " + CPLGetLastErrorMsg());
  const double y_max = raster.y_min + raster.rows * raster.cell;
  double gt[6] = {raster.x_min, raster.cell, 0.0, y_max, 0.0, -raster.cell};
  ds->SetGeoTransform(gt);
  OGRSpatialReference srs;
  if (import_crs(srs, crs)) ds->SetSpatialRef(&srs);
  GDALRasterBand* band = ds->GetRasterBand(1);
  band->SetNoDataValue(config.nodata);
  std::vector<float> line(static_cast<std::size_t>(raster.cols));
  CPLErr err = CE_None;
  for (int out_row = 0; out_row < raster.rows && err == CE_None; ++out_row) {
    const int src_row = raster.row0_south ? raster.rows - 1 - out_row : out_row;
    for (int c = 0; c < raster.cols; ++c) {
      const float v = raster.at(c, src_row);
      line[static_cast<std::size_t>(c)] = std::isnan(v) ? static_cast<float>(config.nodata) : v;
    }
    err = band->RasterIO(GF_Write, 0, out_row, raster.cols, 1, line.data(), raster.cols, 1, GDT_Float32, 0, 0);
  }
  GDALClose(ds);
  if (err != CE_None) throw std::runtime_error("writing " + path + " failed: " + CPLGetLastErrorMsg());
}

// ---- PNG preview --------------------------------------------------------------------------

Rgb height_colour(double t) {
  if (!(t >= 0.0)) t = 0.0;
  if (t > 1.0) t = 1.0;
  const double f = t * (kRamp.size() - 1);
  const std::size_t i = std::min(static_cast<std::size_t>(f), kRamp.size() - 2);
  const double u = f - static_cast<double>(i);
  const auto ch = [&](int k) {
    return static_cast<unsigned char>(std::lround(255.0 * ((1.0 - u) * kRamp[i][k] + u * kRamp[i + 1][k])));
  };
  return {ch(0), ch(1), ch(2)};
}

void write_png_preview(const std::string& path, const RasterView& raster, const PngPreviewConfig& config,
                       double height_offset) {
  if (raster.cols <= 0 || raster.rows <= 0) throw std::invalid_argument("write_png_preview: empty raster");
  const int factor = std::max(1, (std::max(raster.cols, raster.rows) + config.max_size_px - 1) / config.max_size_px);
  const int w = (raster.cols + factor - 1) / factor, h = (raster.rows + factor - 1) / factor;
  // Max-pool into the preview grid (row 0 = north).
  std::vector<float> pooled(static_cast<std::size_t>(w) * h, std::numeric_limits<float>::quiet_NaN());
  float lo = std::numeric_limits<float>::infinity(), hi = -lo;
  for (int r = 0; r < raster.rows; ++r) {
    const int north_row = raster.row0_south ? raster.rows - 1 - r : r;
    for (int c = 0; c < raster.cols; ++c) {
      const float v = raster.at(c, r);
      if (std::isnan(v)) continue;
      float& p = pooled[static_cast<std::size_t>(north_row / factor) * w + c / factor];
      if (std::isnan(p) || v > p) p = v;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
  if (!(hi >= lo)) lo = hi = 0.0f;
  const double span = hi > lo ? hi - lo : 1.0;
  const int s = config.font_scale, margin = 4 * s;
  const std::string lo_text = format_height(lo + height_offset), hi_text = format_height(hi + height_offset);
  const int label_w = 6 * s * static_cast<int>(std::max(lo_text.size(), hi_text.size()) + 1);
  const int legend_x = w + margin;
  const int img_w = legend_x + config.legend_width_px + margin + label_w;
  const int text_h = 7 * s;
  const int img_h = std::max(h, 3 * text_h + 2 * margin) + 2 * text_h + margin;  // + scale bar row
  Image img(img_w, img_h);
  const Rgb white{255, 255, 255}, black{0, 0, 0};
  img.fill(w, 0, img_w, img_h, white);
  img.fill(0, h, w, img_h, white);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float v = pooled[static_cast<std::size_t>(y) * w + x];
      if (!std::isnan(v)) img.set(x, y, height_colour((v - lo) / span));  // NoData stays transparent
    }
  // Colour bar: high at the top.
  const int bar_top = margin, bar_bottom = std::max(h, 3 * text_h + 2 * margin) - margin;
  for (int y = bar_top; y < bar_bottom; ++y) {
    const double t = 1.0 - static_cast<double>(y - bar_top) / std::max(1, bar_bottom - bar_top - 1);
    img.fill(legend_x, y, legend_x + config.legend_width_px, y + 1, height_colour(t));
  }
  const int label_x = legend_x + config.legend_width_px + s * 2;
  img.text(label_x, bar_top, hi_text, s, black);
  img.text(label_x, (bar_top + bar_bottom - text_h) / 2, format_height(0.5 * (lo + hi) + height_offset), s, black);
  img.text(label_x, bar_bottom - text_h, lo_text, s, black);
  // Scale bar: a round length near a quarter of the image width.
  const double metres_per_px = raster.cell * factor;
  const double target = 0.25 * w * metres_per_px;
  double len = std::pow(10.0, std::floor(std::log10(std::max(target, 1e-3))));
  for (double m : {5.0, 2.0, 1.0})
    if (len * m <= target) {
      len *= m;
      break;
    }
  const int bar_px = std::max(1, static_cast<int>(std::lround(len / metres_per_px)));
  const int sy = img_h - text_h - margin / 2;
  img.fill(margin, sy + text_h / 2 - s / 2, margin + bar_px, sy + text_h / 2 + s / 2 + 1, black);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g m", len);
  img.text(margin + bar_px + 2 * s, sy, buf, s, black);
  write_png(path, img);
}

}  // namespace georeg::model
