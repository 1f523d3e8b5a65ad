#pragma once
// Raster outputs of the model build (height_map.tif, height_map.png) and the
// CRS helpers they and the DEM reader share (GDAL / OGR).
#include <cstddef>
#include <string>

namespace georeg::model {

/// WKT (horizontal part only) of a CRS given as "EPSG:25832", a WKT text, a
/// PROJ string or an OGC URN. Throws InputError(source, "field 'crs'", ...)
/// when GDAL does not recognise it.
std::string crs_to_wkt(const std::string& crs, const std::string& source = "crs");

/// True when both CRSs (any form crs_to_wkt accepts) describe the same
/// horizontal CRS; vertical parts and axis-order conventions are ignored.
bool same_horizontal_crs(const std::string& a, const std::string& b);

/// A short human-readable name, e.g. "ETRS89 / UTM zone 32N (EPSG:25832)";
/// "(none)" for an empty input.
std::string crs_display_name(const std::string& crs);

/// Read-only view of a float raster in the world CRS; NaN = NoData.
struct RasterView {
  const float* data = nullptr;  ///< rows·cols values, row-major
  int cols = 0, rows = 0;
  double x_min = 0.0;  ///< west edge [world m]
  double y_min = 0.0;  ///< south edge [world m]
  double cell = 1.0;   ///< square cells [m]
  bool row0_south = true;  ///< row 0 is the southern row (else the northern one)
  float at(int col, int row) const {
    return data[static_cast<std::size_t>(row) * static_cast<std::size_t>(cols) + static_cast<std::size_t>(col)];
  }
};

struct GeoTiffConfig {
  /// Value written for NaN cells and declared as NoData.
  double nodata = -9999.0;
  /// GDAL GTiff compression (NONE, LZW, DEFLATE, ZSTD).
  std::string compression = "DEFLATE";
};

template <class V>
void describe(V& v, GeoTiffConfig& c) {
  v.field("nodata", c.nodata, "NoData value written for empty cells of height_map.tif");
  v.field("compression", c.compression, "GeoTIFF compression: NONE, LZW, DEFLATE or ZSTD");
}

/// Writes a single-band float32 GeoTIFF, north-up, geotransform in the world
/// CRS, CRS and NoData set, so GIS tools open it georeferenced.
void write_geotiff(const std::string& path, const RasterView& raster, const std::string& crs,
                   const GeoTiffConfig& config = {});

struct PngPreviewConfig {
  /// Longest side of the image part [px]; larger rasters are reduced by the
  /// maximum over blocks (keeps thin walls visible).
  int max_size_px = 2048;
  /// Width of the colour bar [px] and the margin around it.
  int legend_width_px = 24;
  /// Text scale of the legend labels (multiple of a 5×7 pixel font).
  int font_scale = 2;
};

template <class V>
void describe(V& v, PngPreviewConfig& c) {
  v.field("max_size_px", c.max_size_px, "longest side of height_map.png [px] (max-pooled)").range(16, 65536);
  v.field("legend_width_px", c.legend_width_px, "width of the colour bar [px]").range(4, 512);
  v.field("font_scale", c.font_scale, "size of the legend digits (multiple of a 5x7 font)").range(1, 16);
}

/// Writes an RGBA PNG preview: heights colour-coded (dark blue = low → yellow
/// = high), NoData transparent, north up, with a colour bar labelled with the
/// minimum, middle and maximum height [m] and a scale bar.
/// `height_offset` is added to the labels (e.g. the origin z, to print world heights).
void write_png_preview(const std::string& path, const RasterView& raster,
                       const PngPreviewConfig& config = {}, double height_offset = 0.0);

/// RGB colour of t ∈ [0, 1] on the preview's colour scale (clamped).
struct Rgb {
  unsigned char r, g, b;
};
Rgb height_colour(double t);

}  // namespace georeg::model
