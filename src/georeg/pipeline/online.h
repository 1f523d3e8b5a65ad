#pragma once
// `georeg run --online`: the data processed in time order as it would arrive
// on the UAV. Each scan goes through the odometry; its georeferenced pose
// T_map_body = T_map_odom · T_odom_body is emitted at once with the newest
// anchor T_map_odom available:
//
//   gnss      before the first accepted local map: yaw from the attitude
//             (+ meridian convergence, [P] III-C), position from the raw GNSS
//             interpolated at the scan (as good as raw GNSS, no better)
//   refined   T_map_odom of the newest accepted local map ([P] III-C/D)
//
// Every closed local map's grid search runs on a worker thread while the
// odometry goes on; its result replaces the anchor when it is accepted. The
// pose graph is a batch stage and does not run here. Latency of a pose: wall
// time from the moment its scan was handed to the odometry (read from disk)
// to the moment its pose was written.
#include <cstddef>
#include <iosfwd>
#include <vector>

#include "georeg/io/dataset.h"
#include "georeg/model/model_builder.h"
#include "georeg/pipeline/run.h"

namespace georeg::pipeline {

struct OnlineOptions {
  bool quiet = false;
  std::size_t max_scans = 0;  ///< only the first N scans (0 = all)
};

struct OnlineResult {
  std::size_t poses = 0;             ///< emitted
  std::size_t without_anchor = 0;    ///< scans before any GNSS / attitude: no pose emitted
  std::size_t from_gnss = 0, from_refined = 0;
  std::size_t local_maps = 0, accepted = 0;
  std::vector<double> latency_ms;    ///< per emitted pose
  double median_latency_ms = 0.0, p95_latency_ms = 0.0;
  std::vector<double> search_delay_ms;  ///< local map closed -> its refinement available
  double median_search_delay_ms = 0.0;
  double seconds = 0.0;
};

/// Runs the online mode; writes one CSV row per emitted pose to `poses_csv`:
/// scan, t, x, y, z (world CRS), qx, qy, qz, qw, anchor (gnss | refined), latency_ms.
OnlineResult run_online(const io::Dataset& dataset, const model::BuiltModel& model, const RunConfig& config,
                        std::ostream& poses_csv, const OnlineOptions& options = {});

/// q-quantile (0..1) of values (nearest rank; 0 when empty).
double quantile(std::vector<double> values, double q);

}  // namespace georeg::pipeline
