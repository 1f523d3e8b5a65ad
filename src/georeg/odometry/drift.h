#pragma once
// Odometry drift against ground truth, KITTI style (Geiger et al. 2012):
//
//   ATE: the whole estimated trajectory rigidly aligned (SE(3), Umeyama) to
//        the truth at the matched stamps; RMSE and maximum of the remaining
//        position error, also as % of the truth path length. (A straight
//        flight leaves the roll about the line free: then points 1 m along
//        each pose's body axes join the alignment.)
//   RPE: for every start scan i and segment length L (10, 20, ..., 100 m of
//        truth path), the scan j where the path from i first reaches L:
//        E = (T_true,i⁻¹ T_true,j)⁻¹ (T_est,i⁻¹ T_est,j); translational error
//        |t(E)| / L [%] and rotational error angle(E) / L [deg/m], averaged
//        over all (i, L) pairs (per length too).
// Poses are matched by stamp (|Δt| ≤ stamp_tolerance_s); truth in any frame
// (world CRS is fine: positions are taken relative to the first truth pose).
#include <cstddef>
#include <vector>

#include "georeg/sensors/measurements.h"

namespace georeg::odometry {

struct DriftConfig {
  std::vector<double> segment_lengths_m{10, 20, 30, 40, 50, 60, 70, 80, 90, 100};
  std::size_t start_step = 1;          ///< every start_step-th matched pose starts segments (KITTI: 10 frames)
  double stamp_tolerance_s = 1e-4;     ///< estimate and truth stamps match within this [s]
};
template <class V>
void describe(V& v, DriftConfig& c) {
  v.field("segment_lengths_m", c.segment_lengths_m, "RPE segment lengths along the truth path [m]").range(1e-3, 1e9);
  v.field("start_step", c.start_step, "segments start at every this-many-th matched pose").range(1, 1000000);
  v.field("stamp_tolerance_s", c.stamp_tolerance_s, "estimate and truth stamps match within this [s]").range(0.0, 10.0);
}

struct SegmentDrift {
  double length_m = 0.0;
  std::size_t count = 0;             ///< segments of this length
  double translation_pct = 0.0;      ///< mean |t(E)| / L [%]
  double rotation_deg_per_m = 0.0;   ///< mean angle(E) / L [deg/m]
};

struct DriftResult {
  std::size_t matched = 0;           ///< estimated poses with a truth pose at their stamp
  std::size_t unmatched = 0;         ///< estimated poses without one
  double path_length_m = 0.0;        ///< truth path over the matched poses [m]
  double ate_rmse_m = 0.0, ate_max_m = 0.0;
  double ate_rmse_pct = 0.0, ate_max_pct = 0.0;  ///< of path_length_m
  double rpe_translation_pct = 0.0;  ///< mean over all segments of all lengths [%]
  double rpe_rotation_deg_per_m = 0.0;
  std::size_t segments = 0;
  std::vector<SegmentDrift> per_length;
};

/// Throws InputError (source "drift") with fewer than 3 matched poses.
DriftResult evaluate_drift(const sensors::Trajectory& estimate, const sensors::Trajectory& truth,
                           const DriftConfig& config = {});

}  // namespace georeg::odometry
