#pragma once
// Does the model cover the flight? Checked before any long work (`georeg
// run`): the raw GNSS positions, in the model's map frame, against the
// model's horizontal extent grown by a margin (GNSS is metres off near
// buildings, and the grid search looks R metres around it). Gross GNSS
// outliers make some fixes fall outside, so only a small fraction has to
// lie inside; a model of another town leaves none.
#include <Eigen/Geometry>

#include <cstddef>
#include <string>
#include <vector>

namespace georeg::pipeline {

struct CoverageConfig {
  double margin_m = 50.0;       ///< grow the model's horizontal extent by this [m]
  double min_fraction = 0.05;   ///< error below this fraction of fixes inside
  double warn_fraction = 0.5;   ///< warning below this fraction (a partly covered flight)
};
template <class V>
void describe(V& v, CoverageConfig& c) {
  v.field("margin_m", c.margin_m, "model extent grown by this for the coverage check [m]").range(0.0, 1e5);
  v.field("min_fraction", c.min_fraction, "error when fewer GNSS fixes than this fraction lie over the model")
      .range(0.0, 1.0);
  v.field("warn_fraction", c.warn_fraction, "warning when fewer than this fraction lie over the model")
      .range(0.0, 1.0);
}

struct Coverage {
  std::size_t fixes = 0, inside = 0;
  double fraction() const { return fixes ? double(inside) / double(fixes) : 0.0; }
};

/// Counts the fixes (map frame of the model) inside its grown horizontal extent.
Coverage model_coverage(const std::vector<Eigen::Vector3d>& fixes_map, const Eigen::AlignedBox3d& model_bounds_map,
                        const CoverageConfig& config);

/// Throws InputError (source `model_name`, field "extent") when the fraction
/// is below min_fraction or there is no fix at all; returns a warning text
/// (empty when none) below warn_fraction.
std::string require_coverage(const Coverage& c, const Eigen::AlignedBox3d& model_bounds_map,
                             const CoverageConfig& config, const std::string& model_name);

}  // namespace georeg::pipeline
