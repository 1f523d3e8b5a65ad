#pragma once
// Position error of an estimated trajectory against ground truth at the
// estimate's stamps (DESIGN.md §6): the truth is interpolated linearly in
// position between its two neighbouring poses (at most max_gap_s apart), so
// a 200 Hz truth matches any estimate stamp inside its span.
#include <Eigen/Core>

#include <cstddef>
#include <limits>
#include <optional>
#include <vector>

#include "georeg/sensors/measurements.h"

namespace georeg::eval {

/// Truth position at t, interpolated; nullopt outside the truth's span or
/// across a gap longer than max_gap_s.
std::optional<Eigen::Vector3d> position_at(const sensors::Trajectory& truth, double t, double max_gap_s);

struct ErrorSample {
  double t = 0.0;                                    ///< stamp [s]
  Eigen::Vector3d error = Eigen::Vector3d::Zero();   ///< estimate − truth [m]
};

/// Per-pose errors of the estimate's poses that have a truth position.
std::vector<ErrorSample> position_errors(const sensors::Trajectory& estimate, const sensors::Trajectory& truth,
                                         double max_gap_s);

struct PositionError {
  std::size_t n = 0;            ///< poses with a truth position
  std::size_t unmatched = 0;    ///< poses without one (outside the truth, or in a gap)
  double rmse_m = std::numeric_limits<double>::quiet_NaN();     ///< 3D
  double rmse_2d_m = std::numeric_limits<double>::quiet_NaN();  ///< horizontal
  double max_m = std::numeric_limits<double>::quiet_NaN();      ///< largest 3D error
  /// Mean error vector: the bias every pose shares (e.g. a model whose facades
  /// are off: what no fusion of these poses can remove). NaN when n = 0.
  Eigen::Vector3d mean_m = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  bool valid() const { return n > 0; }
};

/// RMSE / max / mean of the errors (n = 0: NaN figures, valid() false).
PositionError summarize(const std::vector<ErrorSample>& errors, std::size_t unmatched = 0);
PositionError position_error(const sensors::Trajectory& estimate, const sensors::Trajectory& truth, double max_gap_s);

}  // namespace georeg::eval
