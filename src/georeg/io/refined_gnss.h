#pragma once
// refined_gnss.csv (DESIGN.md §5): one row per local map, accepted or not,
// written by `georeg refine` and read by `georeg optimize`.
//
// Columns (CSV with a header row, see csv.h for the general format):
//   t            reference stamp of the local map [s] (sensor clock)
//   x, y, z      refined body position in the WORLD CRS (double, not the map frame)
//   qx qy qz qw  refined body orientation (body -> world), unit quaternion
//   accepted     1 when the refined pose passed s_W > gamma and both kappa < tau, else 0
//   score        plausibility s_W of the best hypothesis ([P] III-D eq. 4); nan when none was scored
//   kappa_model  condition number model -> local map ([P] III-D); inf when slipping, nan when not computed
//   kappa_local  condition number local map -> model
//   n_hypotheses grid offsets tried ([P] III-C); 0 when the search did not run
//   search_ms    wall time of the grid search incl. scoring [ms]
//   reason       empty for accepted rows; for rejected rows a short text
//                saying why: e.g. "no GNSS within the local map's window",
//                "local map outside the model's extent", "empty filtered map",
//                "s_W 0.62 <= gamma 0.8", "kappa_local inf >= tau 100".
//
// Rejected rows carry the best converged pose when the search ran (for
// plotting), or nan position / orientation when there is none (never a
// fabricated pose). Consumers must use only rows with accepted = 1; the
// reader guarantees those have finite positions and a unit quaternion.
//
// Reading errors are InputError naming the file, the line and the column
// (missing column, bad number, accepted not 0/1, accepted row with a
// non-finite position or a non-unit quaternion, stamps not strictly
// increasing, negative n_hypotheses / search_ms).
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <iosfwd>
#include <limits>
#include <string>
#include <vector>

namespace georeg::io {

struct RefinedGnssRow {
  double t = 0.0;
  Eigen::Vector3d p_world = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  Eigen::Quaterniond q_world_body{std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN(),
                                  std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
  bool accepted = false;
  double score = std::numeric_limits<double>::quiet_NaN();        ///< s_W
  double kappa_model = std::numeric_limits<double>::quiet_NaN();  ///< model -> local
  double kappa_local = std::numeric_limits<double>::quiet_NaN();  ///< local -> model
  long long n_hypotheses = 0;
  double search_ms = 0.0;
  std::string reason;  ///< empty when accepted
};

/// The header row, in file order.
const std::vector<std::string>& refined_gnss_columns();

/// Writes the rows. std::invalid_argument for an accepted row with a
/// non-finite pose or a non-increasing stamp (what the reader refuses);
/// InputError when the file cannot be created.
void write_refined_gnss(const std::string& path, const std::vector<RefinedGnssRow>& rows);
void write_refined_gnss(std::ostream& out, const std::vector<RefinedGnssRow>& rows);

std::vector<RefinedGnssRow> read_refined_gnss(const std::string& path);
/// In-memory entry point; `name` names the input in errors.
std::vector<RefinedGnssRow> read_refined_gnss(std::istream& in, const std::string& name);

}  // namespace georeg::io
