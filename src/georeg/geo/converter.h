#pragma once
// GNSS geodetic coordinates (EPSG:4979: lat, lon, ellipsoidal height) <-> the
// world CRS (projected E, N + normal/geoid height), with PROJ ([P] III-C: the
// GNSS prior is expressed in the model's CRS).
//
// Heights. GNSS gives ellipsoidal heights h; CityGML / DEM heights are normal
// (or orthometric) heights H = h - N, N the geoid undulation. PROJ knows the
// proper grid for many vertical CRSs (e.g. GCG2016 for DHHN2016) but, when the
// grid is not installed, silently falls back to a "ballpark" vertical
// transformation H = h (48 m wrong in Germany). GeoConverter never uses a
// ballpark operation: it inspects what PROJ offers and, when only ballpark
// candidates exist, uses the configured substitute instead and logs which one
// (see HeightMode). height_source() says what is in use.
#include <Eigen/Core>

#include <array>
#include <memory>
#include <string>
#include <utility>

#include "georeg/geo/srs.h"

namespace georeg::geo {

enum class HeightMode {
  /// PROJ's own non-ballpark operation to the world CRS's vertical CRS when
  /// one is named and its grids are installed; otherwise the geoid grid.
  kAuto,
  /// Always H = h - N(lat, lon) from `geoid_grid` (default EGM96).
  kGeoidGrid,
  /// H = h - height_offset_m (one constant undulation for the whole area).
  kConstantOffset,
  /// H = h: world heights are ellipsoidal (no conversion).
  kEllipsoidal,
};
constexpr auto enum_entries(HeightMode) {
  return std::array{std::pair{HeightMode::kAuto, "auto"},
                    std::pair{HeightMode::kGeoidGrid, "geoid_grid"},
                    std::pair{HeightMode::kConstantOffset, "constant_offset"},
                    std::pair{HeightMode::kEllipsoidal, "ellipsoidal"}};
}

/// Default geoid grid: EGM96 15' as shipped by Debian's proj-data.
inline constexpr const char* kDefaultGeoidGrid = "egm96_15.gtx";

struct GeoConfig {
  std::string gnss_crs = "EPSG:4979";  ///< geodetic 3D CRS of the GNSS fixes
  HeightMode height_mode = HeightMode::kAuto;
  /// Geoid grid (file path, or a name PROJ finds in its data folders) giving
  /// N(lat, lon) [m]; empty = EGM96 (egm96_15.gtx). A better one for Germany:
  /// the BKG GCG2016 grid, e.g. de_bkg_gcg2016.tif.
  std::string geoid_grid;
  /// N for HeightMode::kConstantOffset: H = h - height_offset_m [m].
  double height_offset_m = 0.0;
};
template <class V>
void describe(V& v, GeoConfig& c) {
  v.field("gnss_crs", c.gnss_crs, "geodetic 3D CRS of the GNSS fixes (lat, lon, ellipsoidal h)");
  v.field("height_mode", c.height_mode,
          "ellipsoidal -> world height: auto = PROJ's grid operation if installed, else the geoid "
          "grid; geoid_grid; constant_offset (H = h - height_offset_m); ellipsoidal (H = h). "
          "PROJ's ballpark height transformations (H = h) are always refused");
  v.field("geoid_grid", c.geoid_grid,
          "geoid undulation grid file or PROJ grid name; empty = EGM96 egm96_15.gtx from proj-data");
  v.field("height_offset_m", c.height_offset_m,
          "constant geoid undulation N for height_mode constant_offset [m]")
      .range(-200.0, 200.0);
}

/// Geodetic coordinates. Order in the API is always lat, lon (degrees).
struct Geodetic {
  double lat_deg = 0.0;
  double lon_deg = 0.0;
  double h_m = 0.0;  ///< ellipsoidal height [m]
};

/// Converts between the GNSS CRS and the world CRS. Thread-safe (one PROJ
/// context per converter, calls serialised); copies share the PROJ state.
class GeoConverter {
 public:
  /// `world_crs`: any form parse_srs_name() accepts. Throws InputError for an
  /// unknown CRS, for a world CRS that is not projected, for a configured
  /// geoid grid that cannot be opened, and when PROJ offers only a ballpark
  /// horizontal transformation between gnss_crs and world_crs.
  explicit GeoConverter(const std::string& world_crs, const GeoConfig& config = {});
  ~GeoConverter();
  GeoConverter(const GeoConverter&);
  GeoConverter& operator=(const GeoConverter&);
  GeoConverter(GeoConverter&&) noexcept;
  GeoConverter& operator=(GeoConverter&&) noexcept;

  /// lat, lon [deg], ellipsoidal h [m] -> world (E, N, H) [m].
  Eigen::Vector3d to_world(double lat_deg, double lon_deg, double h_m) const;
  Eigen::Vector3d to_world(const Geodetic& g) const { return to_world(g.lat_deg, g.lon_deg, g.h_m); }
  /// world (E, N, H) -> lat, lon [deg], ellipsoidal h [m].
  Geodetic to_geodetic(const Eigen::Vector3d& world) const;

  /// Height offset used at a point: h - H [m] (the geoid undulation N for
  /// the grid modes, height_offset_m, or 0).
  double height_offset(double lat_deg, double lon_deg) const;
  /// Geoid undulation N of the configured grid (EGM96 by default) [m],
  /// whatever the height mode.
  double geoid_undulation(double lat_deg, double lon_deg) const;

  /// Meridian convergence gamma [rad] at a point: the angle from true north
  /// to grid north, positive when grid north lies east of true north (east of
  /// the central meridian in the northern hemisphere). An ENU yaw (counter-
  /// clockwise from east, e.g. the attitude's) becomes a grid yaw as
  /// yaw_grid = yaw_enu + gamma, i.e. R_grid_enu = Rz(gamma).
  double meridian_convergence(double lat_deg, double lon_deg) const;

  const SrsInfo& world_srs() const;
  const GeoConfig& config() const;
  /// What the horizontal operation is (PROJ's name and accuracy).
  std::string horizontal_operation() const;
  /// Which height conversion is in use, in words (e.g. "geoid grid
  /// egm96_15.gtx (EGM96) instead of PROJ's ballpark ...").
  std::string height_source() const;

 private:
  struct Impl;
  std::shared_ptr<Impl> impl_;
};

}  // namespace georeg::geo
