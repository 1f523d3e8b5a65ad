#pragma once
// Airborne laser scanning (ALS) of the TRUE world, as the survey flights
// behind NRW's point clouds see it: parallel strips flown high above, every
// ray cast against the world (roofs with overhangs, dormers, trees over
// roofs, cars), first and (through vegetation) last returns, classified
// like an ASPRS LAS: 2 ground, 6 building, 5 high vegetation, 1 unclassified.
#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

#include "georeg/sim/raycaster.h"

namespace georeg::sim {

struct AlsConfig {
  double density_pts_m2 = 6.0;        ///< first returns per m² (NRW: 4-10)
  double flying_height_m = 800.0;     ///< above the ground [m]
  double half_fov_deg = 20.0;         ///< scan half-angle across the strip [deg]
  double strip_overlap = 0.2;         ///< overlap of neighbouring strips (fraction of swath)
  double noise_sigma_m = 0.03;        ///< range noise [m]
  double last_return_probability = 0.5;  ///< chance that a vegetation hit also yields a last return below
  double margin_m = 0.0;              ///< area beyond the world bounds' inner edge to leave out [m]
};

template <class V>
void describe(V& v, AlsConfig& c) {
  v.field("density_pts_m2", c.density_pts_m2, "ALS first-return density [1/m^2] (NRW: 4-10)").range(0.01, 1000.0);
  v.field("flying_height_m", c.flying_height_m, "flying height above ground [m]").range(10.0, 10000.0);
  v.field("half_fov_deg", c.half_fov_deg, "scan half angle across the strip [deg]").range(0.1, 60.0);
  v.field("strip_overlap", c.strip_overlap, "overlap of neighbouring strips").range(0.0, 0.9);
  v.field("noise_sigma_m", c.noise_sigma_m, "range noise sigma [m]").range(0.0, 1.0);
  v.field("last_return_probability", c.last_return_probability,
          "chance that a vegetation first return also yields a last return").range(0.0, 1.0);
  v.field("margin_m", c.margin_m, "leave out this strip along the world border [m]").range(0.0, 1000.0);
}

/// ALS points in the world CRS (double) with an ASPRS class each.
struct AlsPoints {
  std::vector<Eigen::Vector3d> xyz;      ///< world CRS
  std::vector<std::uint8_t> classification;  ///< 1, 2, 5, 6
  std::vector<std::uint16_t> intensity;
  std::vector<std::uint8_t> return_number, number_of_returns;
  std::string crs;
};

/// ASPRS class of a label: ground 2, building 6, vegetation 5, anything else 1.
std::uint8_t asprs_class(sensors::Label l);

/// Simulates the survey over the world's bounds. Deterministic for a seed.
AlsPoints simulate_als(const RayCaster& truth, const AlsConfig& config, std::uint64_t seed);

/// Writes LAS 1.4 (point format 6, scale 1 mm, offset = lower-left), CRS as WKT VLR.
void write_als_las(const std::string& path, const AlsPoints& points);

}  // namespace georeg::sim
