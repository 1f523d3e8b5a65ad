#pragma once
// Ray casting against the true world with Embree 3 (batched, thread-safe).
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstddef>
#include <memory>

#include "georeg/sensors/point_cloud.h"
#include "georeg/sim/world.h"

namespace georeg::sim {

/// Embree scene of a World: static mesh, ground grid, and one instance per
/// moving object. The World must outlive the RayCaster.
class RayCaster {
 public:
  struct Hit {
    float range = 0.0f;         ///< distance along the (unit) direction [m]; valid when hit
    sensors::Label label = sensors::Label::kUnknown;
    bool hit = false;
    float cos_incidence = 0.0f; ///< |cos| of the angle between ray and surface normal
  };

  explicit RayCaster(const World& world);
  ~RayCaster();
  RayCaster(const RayCaster&) = delete;
  RayCaster& operator=(const RayCaster&) = delete;
  RayCaster(RayCaster&&) noexcept;
  RayCaster& operator=(RayCaster&&) noexcept;

  /// Moves the moving objects to their poses at absolute time t. Not thread-safe
  /// against cast(); call it between casts (simulate_scan uses the time set
  /// last for the whole scan: call set_time(stamp + 0.5 / rate) before it).
  void set_time(double t);
  double time() const;

  /// Casts n rays (map frame; dirs must be unit length) up to max_range.
  /// Batched (rtcIntersect1M streams of up to 256 rays); thread-safe (const) once constructed.
  void cast(const Eigen::Vector3f* origins, const Eigen::Vector3f* dirs, std::size_t n, float max_range,
            Hit* out) const;
  Hit cast(const Eigen::Vector3f& origin, const Eigen::Vector3f& dir, float max_range) const;

  /// Share of sky directions above `min_elevation_deg` (uniform over the
  /// spherical cap, `n_rays` deterministic Fibonacci directions) whose ray from
  /// `antenna_map` hits something within `max_range_m` (for GNSS multipath).
  double sky_blocked_fraction(const Eigen::Vector3d& antenna_map, double min_elevation_deg = 10.0,
                              int n_rays = 256, double max_range_m = 1000.0) const;
  /// Sky view: the blocked fraction and the mean direction of the blocked rays
  /// (unit, map frame; zero when nothing is blocked).
  struct SkyView {
    double blocked_fraction = 0.0;
    Eigen::Vector3d blocked_direction = Eigen::Vector3d::Zero();
  };
  SkyView sky_view(const Eigen::Vector3d& antenna_map, double min_elevation_deg = 10.0, int n_rays = 256,
                   double max_range_m = 1000.0) const;

  /// True ground height at map (x, y) (terrain only, no buildings).
  double ground_height(double x, double y) const;
  /// Height of the highest surface below `z_from` at (x, y) (ray cast downwards:
  /// roofs, trees, ground); the ground height when nothing else is there.
  double surface_height(double x, double y, double z_from = 1.0e4) const;
  /// Distance from p (map) to the nearest static surface (ground included,
  /// moving objects not), capped at max_distance_m.
  double clearance(const Eigen::Vector3d& p, double max_distance_m = 100.0) const;

  const World& world() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace georeg::sim
