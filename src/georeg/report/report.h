#pragma once
// `georeg report` (issue 8 item 4): one self-contained HTML file for a
// `georeg run` output folder — Table I of [P] (with a simulated dataset's
// truth), position error over time for raw / refined / optimised, a top-down
// view like [P] Fig. 5 (model height map coloured by height; map points
// placed with the raw-GNSS and with the refined-GNSS optimisation; the
// trajectory; accepted and rejected local maps) and the timing per stage.
// The figures are also written as PNG files beside the HTML, which embeds
// them (base64), so the HTML alone can be mailed or archived.
//
// Inputs it cannot find (no truth, no model, no scans) leave their part out
// with a note in the report; a result folder that is not one is an InputError.
#include <string>
#include <vector>

#include "georeg/eval/table_one.h"
#include "georeg/io/dataset.h"
#include "georeg/model/model_builder.h"
#include "georeg/report/figures.h"

namespace georeg::report {

struct ReportConfig {
  std::size_t map_scan_stride = 20;  ///< scans used for each overlay map in the top-down view (every n-th)
  double map_voxel_m = 0.5;          ///< voxel of the overlay maps [m]
  bool building_points_only = true;  ///< overlay only points labelled building (walls show the alignment)
  FigureConfig figures;
  eval::EvalConfig eval;
};
template <class V>
void describe(V& v, ReportConfig& c) {
  v.field("map_scan_stride", c.map_scan_stride, "top-down view: every n-th scan for the overlay maps")
      .range(1, 100000);
  v.field("map_voxel_m", c.map_voxel_m, "top-down view: voxel of the overlay maps [m]").range(0.01, 100.0);
  v.field("building_points_only", c.building_points_only,
          "top-down view: overlay only the map points labelled building (walls show the alignment)");
  v.section("figures", c.figures, "figure sizes");
  v.section("eval", c.eval, "evaluation against the truth (Table I)");
}

struct ReportInputs {
  std::string result_dir;                    ///< output folder of `georeg run`
  const io::Dataset* dataset = nullptr;      ///< its dataset (scans for the overlays; truth for Table I); may be null
  const model::BuiltModel* model = nullptr;  ///< its model (height map); may be null
  std::string out_html;                      ///< default RESULT/report.html; PNGs beside it
  std::string name;                          ///< sequence name (default: the result folder's name)
};

struct ReportOutput {
  std::string html;                 ///< path written
  std::vector<std::string> pngs;    ///< paths written
  std::vector<std::string> notes;   ///< what was left out, and why
  bool has_table_one = false;
};

ReportOutput write_report(const ReportInputs& inputs, const ReportConfig& config = {});

/// HTML-escapes & < > " '.
std::string html_escape(const std::string& s);

}  // namespace georeg::report
