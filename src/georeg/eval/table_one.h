#pragma once
// Table I of [P] for one result folder of `georeg run` (DESIGN.md §6):
//
//   raw GNSS              body positions of the raw fixes (lever arm removed)
//                         at the GNSS stamps vs truth/trajectory.tum
//   refined GNSS          accepted rows of refined_gnss.csv at their
//                         reference stamps vs truth/trajectory.tum
//   optimised, raw        trajectory_raw_gnss.tum at the scan stamps vs truth/scans.tum
//   optimised, refined    trajectory.tum (when optimize_summary.json says it
//                         is the refined mode) at the scan stamps vs truth/scans.tum
//
// plus local maps accepted / rejected / falsely accepted (accepted but more
// than false_accept_m off), rejected rows that were within it, the median
// grid-search time, the odometry drift (odometry.tum vs truth/scans.tum,
// odometry/drift.h) and the stage timings of summary.json.
//
// Raw GNSS comes from RESULT/gnss_raw.tum when present (what `georeg run`
// writes), else from the dataset's gnss.csv converted as the graph does.
// Missing result files leave their column empty ("—") with a note; a missing
// truth is an InputError (the table needs a simulated dataset).
#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "georeg/eval/trajectory_error.h"
#include "georeg/io/dataset.h"
#include "georeg/odometry/drift.h"

namespace georeg::eval {

struct EvalConfig {
  double false_accept_m = 0.5;     ///< an accepted local map further off than this is a false accept ([P] IV)
  double truth_max_gap_s = 0.1;    ///< truth poses used for interpolation at most this far apart [s]
  odometry::DriftConfig drift;
};
template <class V>
void describe(V& v, EvalConfig& c) {
  v.field("false_accept_m", c.false_accept_m, "accepted local map further off than this = false accept [m]")
      .range(1e-6, 1e6);
  v.field("truth_max_gap_s", c.truth_max_gap_s, "interpolate the truth only between poses this close [s]")
      .range(1e-6, 1e3);
  v.section("drift", c.drift, "odometry drift (KITTI-style ATE/RPE)");
}

struct LocalMapCounts {
  std::size_t total = 0, accepted = 0, rejected = 0;
  std::size_t false_accepts = 0;     ///< accepted and > false_accept_m off
  std::size_t rejected_within = 0;   ///< rejected although within false_accept_m (a lost fix, not an error)
  std::size_t without_truth = 0;     ///< rows outside the truth trajectory
  double median_search_ms = 0.0;     ///< rows whose grid search ran
};

/// The per-pose errors behind Table I's four columns (estimate − truth, by stamp).
struct ErrorSeries {
  std::vector<ErrorSample> raw_gnss, refined, optimised_raw, optimised_refined;
};

struct TableOne {
  std::string name;
  PositionError raw_gnss, refined, optimised_raw, optimised_refined;
  ErrorSeries errors;  ///< for figures (georeg report: error over time)
  LocalMapCounts local_maps;
  std::optional<odometry::DriftResult> odometry_drift;
  std::size_t gnss_rejected = 0;                          ///< raw-mode fixes the gate rejected
  std::vector<std::pair<std::string, double>> seconds;    ///< stage timings of summary.json / optimize_summary.json
  std::vector<std::string> notes;                         ///< columns that could not be computed, and why
};

/// Evaluates `result_dir` against the truth of `truth` (a simulated dataset folder).
TableOne evaluate_result(const std::string& result_dir, const io::Dataset& truth, const EvalConfig& config = {},
                         const std::string& name = "");

/// Markdown: Table I (one row per entry, [P]'s four columns), then local maps,
/// drift and timings.
std::string table_one_markdown(const std::vector<TableOne>& rows, const EvalConfig& config = {});
/// JSON of one entry (NaN figures as null).
std::string table_one_json(const TableOne& row, const EvalConfig& config = {});

}  // namespace georeg::eval
