#pragma once
// Files written by `georeg odometry --out OUT`:
//   odometry.tum        t x y z qx qy qz qw per processed scan: body pose in the odom frame (full precision)
//   odometry_scans.csv  per scan: keyframe flag, T_o to the previous keyframe with σ and the
//                       upper triangle of its 6×6 covariance ([ρ; φ], right perturbation),
//                       velocity, gyro bias, point counts, registration diagnostics, time
//   keyframes.csv       id, scan index, stamp, pose (odom)
//   odometry_summary.json  counts, timing and (with truth) drift: summary_json()
//   local_maps.csv      index, t_ref, t_begin, t_end, scans, points, ground points, surfels
//                       per level, path length, pose at t_ref (odom), centre
#include <memory>
#include <string>

#include "georeg/odometry/drift.h"
#include "georeg/odometry/local_map.h"
#include "georeg/odometry/run_odometry.h"
#include "georeg/odometry/scan_odometry.h"
#include "georeg/sensors/measurements.h"

namespace georeg::odometry {

class OdometryWriter {
 public:
  /// Creates `out_dir` and the CSV files (InputError when they cannot be created).
  explicit OdometryWriter(const std::string& out_dir);
  ~OdometryWriter();
  OdometryWriter(const OdometryWriter&) = delete;
  OdometryWriter& operator=(const OdometryWriter&) = delete;

  void write_scan(const ScanOdometry& o);
  void write_local_map(const LocalMap& m);
  /// Writes odometry.tum and flushes the CSV files.
  void close();

  /// The poses written so far (odom frame), as in odometry.tum.
  const sensors::Trajectory& trajectory() const;
  const std::string& dir() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Run summary (and drift, when given) as JSON (odometry_summary.json).
std::string summary_json(const RunSummary& run, const DriftResult* drift = nullptr);
/// The same for the terminal: a few lines, KITTI-style drift table.
std::string summary_text(const RunSummary& run, const DriftResult* drift = nullptr);

}  // namespace georeg::odometry
