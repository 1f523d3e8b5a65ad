#pragma once
// Keyframes and the local registration map built from the most recent ones
// (MARS-style scan-to-local-map odometry; [P] III-B/III-E keyframes, d_o).
//
// A scan becomes a keyframe when the body moved ≥ min_translation_m or turned
// ≥ min_rotation_deg since the last keyframe. The registration map is a
// multi-resolution surfel map (odom frame) of the points of the last
// `window` keyframes. Adding a keyframe adds its points to the map
// incrementally; once the map would hold more than window + slack keyframes
// it is rebuilt from the last `window` ones (slack = 0: exactly the last
// `window`, a full rebuild per keyframe; slack > 0 amortises the rebuild).
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstddef>
#include <deque>
#include <vector>

#include "georeg/surfel/surfel_map.h"

namespace georeg::odometry {

struct KeyframeConfig {
  /// Default levels of the keyframe map: 2 / 1 m (the IMU prediction is good to
  /// centimetres, so the model's coarse 4 m level is not needed; a 0.5 m level
  /// against 0.75 m registration voxels cost 1.7× the time per scan and did not
  /// lower the drift on campus: RPE 0.024 % without it, 0.031 % with it), and
  /// 10 points per surfel (MARS; surfels of 6 points, often one or two ring
  /// segments, have unreliable shapes and bias the registration by cm per
  /// keyframe). (A constructor, not a default member initialiser calling a
  /// factory: that makes GCC 12 -O3 warn "maybe-uninitialized".)
  KeyframeConfig() {
    map.cell_sizes_m = {2.0, 1.0};
    map.min_points = 10;
  }
  /// Keyframe spacing: every keyframe adds one registration's error to the
  /// chain that later scans hang from (d_o, [P] III-E), so fewer keyframes
  /// drift less; the window of K keyframes then spans K · 5 m. A 360° × 90°
  /// sensor (OS-0) sees the same scene after an in-place yaw, so a turn alone
  /// needs no keyframe: at 5° a 37°/s hover-yaw made every second scan a
  /// keyframe, flushed the window within 2 s and let a weakly constrained
  /// pose slide 0.4 m. 1 m / 5° → 5 m / 30° (session 12, `georeg odometry`
  /// on 8 simulated flights): ATE campus 0.041 → 0.015 m, canyon 0.060 →
  /// 0.027, vegetation 0.177 → 0.073, NRW campus 0.075 → 0.022, NRW canyon
  /// 0.085 → 0.030 (docs/architecture.md, odometry). With these keyframes
  /// the campus raw-GNSS pose-graph solve took 13 LM iterations instead of
  /// 4 until the GNSS covariance inflation (graph/config.h) made it 3.
  double min_translation_m = 5.0;   ///< new keyframe after moving this far since the last one [m]
  double min_rotation_deg = 30.0;   ///< ... or turning this much [deg]
  int window = 10;                  ///< K: the registration map holds the last K keyframes
  int slack = 5;                    ///< up to K + slack keyframes before a rebuild from the last K
  double voxel_m = 0.1;             ///< keyframe points are voxel-filtered to this [m] (0 = all)
  surfel::SurfelMapConfig map;      ///< registration map levels (coarse → fine), see the constructor
};
template <class V>
void describe(V& v, KeyframeConfig& c) {
  v.field("min_translation_m", c.min_translation_m, "new keyframe after moving this far since the last one [m]")
      .range(0.0, 1e6);
  v.field("min_rotation_deg", c.min_rotation_deg, "... or after turning this much [deg]").range(0.0, 360.0);
  v.field("window", c.window, "the registration map holds the last K keyframes").range(1, 100000);
  v.field("slack", c.slack,
          "keyframes added incrementally beyond the window before the map is rebuilt from the last K (0 = exact "
          "window, rebuild per keyframe)").range(0, 100000);
  v.field("voxel_m", c.voxel_m, "voxel filter of the keyframe points [m] (0 = keep all)").range(0.0, 100.0);
  v.section("map", c.map, "surfel map of the keyframe window (odom frame)");
}

struct Keyframe {
  std::size_t id = 0;                 ///< running keyframe number
  std::size_t scan_index = 0;         ///< Scan::index of the keyframe scan
  double stamp = 0.0;                 ///< [s]
  Eigen::Isometry3d T_odom_body = Eigen::Isometry3d::Identity();
  std::vector<Eigen::Vector3f> points_body;  ///< deskewed, voxel-filtered, body frame at the stamp
};

/// True when T moved or turned enough from T_last (KeyframeConfig thresholds).
bool is_new_keyframe(const Eigen::Isometry3d& T_odom_last, const Eigen::Isometry3d& T_odom_body,
                     const KeyframeConfig& config);

class KeyframeMap {
 public:
  explicit KeyframeMap(const KeyframeConfig& config);

  bool empty() const { return keyframes_.empty(); }
  /// Keyframes still kept (at most window + slack), oldest first.
  const std::deque<Keyframe>& keyframes() const { return keyframes_; }
  const Keyframe& last() const { return keyframes_.back(); }
  std::size_t num_added() const { return next_id_; }
  /// Registration map (finalized) of the keyframes in the window.
  const surfel::SurfelMap& map() const { return map_; }
  std::size_t rebuilds() const { return rebuilds_; }

  /// Adds a keyframe (its id is assigned here and returned) and updates the map.
  std::size_t add(Keyframe kf);
  /// Replaces the points of the keyframe with `id` (e.g. re-deskewed) and rebuilds the map.
  void replace_points(std::size_t id, std::vector<Eigen::Vector3f> points_body);

 private:
  void rebuild();
  KeyframeConfig config_;
  std::deque<Keyframe> keyframes_;
  surfel::SurfelMap map_;
  std::size_t next_id_ = 0, rebuilds_ = 0;
};

}  // namespace georeg::odometry
