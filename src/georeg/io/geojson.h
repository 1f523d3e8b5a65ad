#pragma once
// GeoJSON (RFC 7946) output: a trajectory as a LineString in EPSG:4326
// (longitude, latitude, ellipsoidal height — the RFC's axis order), and
// regions as Polygons, each a Feature with properties. Coordinates are
// written with 9 decimals of a degree (0.1 mm).
#include <string>
#include <utility>
#include <vector>

namespace georeg::io {

struct GeoVertex {
  double t = 0.0;        ///< stamp [s] (a trajectory vertex)
  double lon_deg = 0.0, lat_deg = 0.0, h_m = 0.0;
};

/// A FeatureCollection with one LineString Feature; properties: name, the
/// source CRS, start/end stamps, vertex count and a "times" array
/// (one stamp per vertex, foreign member of the Feature's properties).
/// Throws InputError when the file cannot be written, std::invalid_argument
/// for fewer than 2 vertices or a non-finite coordinate.
void write_trajectory_geojson(const std::string& path, const std::vector<GeoVertex>& vertices,
                              const std::string& name, const std::string& source_crs);

/// One polygon feature: an exterior ring (closed by the writer) and
/// numeric / string properties.
struct GeoRegion {
  std::vector<GeoVertex> ring;
  std::vector<std::pair<std::string, double>> numbers;
  std::vector<std::pair<std::string, std::string>> strings;
};
/// A FeatureCollection of Polygon features (rings of ≥ 3 vertices).
void write_regions_geojson(const std::string& path, const std::vector<GeoRegion>& regions);

}  // namespace georeg::io
