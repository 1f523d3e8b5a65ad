#pragma once
// Polygons of a city model as read from CityGML or CityJSON ([P] III-A).
#include <Eigen/Core>

#include <cstddef>
#include <map>
#include <string>
#include <vector>

namespace georeg::model {

/// Semantic surface type of a polygon. Closure surfaces are virtual and are
/// skipped unless asked for.
enum class SurfaceType : unsigned char { kWall = 0, kRoof = 1, kGround = 2, kClosure = 3, kOther = 4 };
inline constexpr int kNumSurfaceTypes = 5;
const char* surface_type_name(SurfaceType t);

/// One planar polygon: rings[0] is the exterior ring, rings[1..] are holes.
/// Coordinates are in the world CRS (double), rings are not closed (the last
/// vertex is not a copy of the first).
struct Polygon {
  std::string id;        ///< gml:id or CityJSON "<object id>/<surface index>"; may be empty
  std::string building;  ///< id of the building (or part) it belongs to
  SurfaceType type = SurfaceType::kOther;
  std::vector<std::vector<Eigen::Vector3d>> rings;
};

/// A triangle of the model, world CRS.
struct Triangle {
  Eigen::Vector3d a, b, c;
  SurfaceType type = SurfaceType::kOther;
};

/// Counters a reader fills so `georeg model info` can report what it skipped.
struct ReadStats {
  std::size_t buildings = 0;
  std::size_t polygons_read = 0;
  std::size_t duplicates_skipped = 0;   ///< same gml:id seen again (xlink from a solid)
  std::size_t degenerate_skipped = 0;   ///< < 3 distinct vertices, zero area
  std::size_t non_planar = 0;           ///< kept or skipped, see the reader's doc
  std::size_t closure_skipped = 0;
  std::size_t log_messages_suppressed = 0;  ///< e.g. libcitygml externalReference errors
  std::map<std::string, std::size_t> notes; ///< other named counters
};

/// Everything read from one or more model files.
struct CityModel {
  std::string crs;                    ///< e.g. "EPSG:25832" (horizontal), as parsed
  std::string crs_source;             ///< the srsName / referenceSystem string as found
  std::vector<Polygon> polygons;
  ReadStats stats;
};

}  // namespace georeg::model
