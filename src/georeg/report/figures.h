#pragma once
// The report's figures as images (georeg report, issue 8):
//   error_over_time  position error of raw GNSS, refined GNSS and the two
//                    optimised trajectories over time ([P] Table I's columns
//                    as curves), log-scaled: errors span millimetres to the
//                    hundreds of metres of outlier bursts
//   top_down         like [P] Fig. 5: the model height map coloured by height,
//                    the map points placed with the raw-GNSS and with the
//                    refined-GNSS optimisation, the trajectory, accepted and
//                    rejected local maps
//   timing_chart     seconds per pipeline stage
// Titles, legends and tick labels are drawn into the images, so the PNG
// files stand on their own.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <string>
#include <utility>
#include <vector>

#include "georeg/model/height_map.h"
#include "georeg/report/image.h"

namespace georeg::report {

struct FigureConfig {
  int plot_width_px = 1000;     ///< error and timing plots
  int plot_height_px = 380;
  int topdown_size_px = 1000;      ///< longer side of the top-down view [pixels]
  double topdown_margin_m = 30.0;  ///< area = trajectory and markers grown by this [m]
};
template <class V>
void describe(V& v, FigureConfig& c) {
  v.field("plot_width_px", c.plot_width_px, "width of the error and timing plots [pixels]").range(200, 8000);
  v.field("plot_height_px", c.plot_height_px, "height of the error plot [pixels]").range(100, 8000);
  v.field("topdown_size_px", c.topdown_size_px, "top-down view: its longer side [pixels]").range(200, 16000);
  v.field("topdown_margin_m", c.topdown_margin_m, "top-down view: margin around the trajectory [m]")
      .range(0.0, 10000.0);
}

struct Series {
  std::string name;
  Rgb colour;
  std::vector<double> t;      ///< x [s]
  std::vector<double> value;  ///< y (> 0 for the log axis; others are left out)
  bool markers = false;       ///< dots instead of a line (sparse series: refined GNSS)
};

/// Position error [m] over time [s], log y axis. Empty series are listed in the legend as "(none)".
Image error_over_time(const std::vector<Series>& series, const std::string& title, const FigureConfig& config);

/// Horizontal bars, one per stage, seconds at their end.
Image timing_chart(const std::vector<std::pair<std::string, double>>& stages, const FigureConfig& config);

struct TopDownLayer {
  std::string name;
  Rgb colour;
  std::vector<Eigen::Vector2d> xy;  ///< world CRS
};

struct TopDownInputs {
  const model::HeightMap* height_map = nullptr;  ///< may be null (no model)
  Eigen::Vector3d model_origin = Eigen::Vector3d::Zero();  ///< world = height-map frame + origin
  std::vector<TopDownLayer> points;                  ///< drawn as single pixels, in order
  std::vector<Eigen::Vector2d> trajectory;           ///< world CRS, drawn as a line
  std::vector<Eigen::Vector2d> accepted, rejected;   ///< local maps (world CRS): disks / crosses
};

/// The view covers the trajectory and markers plus the margin (north up).
/// `extent_world` receives [x_min, y_min, x_max, y_max] of the image.
Image top_down(const TopDownInputs& in, const FigureConfig& config, Eigen::Vector4d* extent_world = nullptr);

/// Height colour ramp (dark blue → green → yellow) for s in [0, 1].
Rgb height_colour(double s);

}  // namespace georeg::report
