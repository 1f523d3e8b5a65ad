#pragma once
// `georeg refine` over a dataset folder: odometry (or OUT/odometry.tum
// reused), every local map refined against the model as it closes
// (refine.h), OUT/refined_gnss.csv (+ OUT/refine_hypotheses.csv on request).
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "georeg/geo/converter.h"
#include "georeg/georef/refine.h"
#include "georeg/io/dataset.h"
#include "georeg/model/model_builder.h"
#include "georeg/odometry/run_odometry.h"

namespace georeg::georef {

struct RefineRunOptions {
  bool debug_hypotheses = false;  ///< also write OUT/refine_hypotheses.csv
  bool rerun_odometry = false;    ///< run the odometry even when OUT/odometry.tum exists
  std::size_t max_scans = 0;      ///< only the first N scans (0 = all)
  bool quiet = false;             ///< no progress line
};

struct RefineRunSummary {
  std::vector<io::RefinedGnssRow> rows;
  std::size_t accepted = 0;
  std::size_t accepted_backward = 0;     ///< of those, by a later map (RefineConfig::track_backward)
  bool reused_odometry = false;          ///< local maps rebuilt from OUT/odometry.tum
  odometry::RunSummary odometry;
  double median_search_ms = 0.0;         ///< over local maps whose search ran
  std::vector<std::string> files;        ///< written
};

/// GNSS lat/lon/h -> the model's world CRS; a model CRS known only as WKT
/// that PROJ cannot name falls back to the dataset's CRS (with a warning).
geo::GeoConverter model_gnss_converter(const io::Dataset& dataset, const model::BuiltModel& model,
                                       const geo::GeoConfig& config);

/// What refine_local_map needs from a dataset and a model: GNSS fixes in the
/// model's map frame (the model's CRS; a WKT-only model CRS PROJ cannot name
/// falls back to the dataset's), attitude, meridian convergence, magnetometer
/// flag, and the height-map blocks (owned here; inputs points at them, so
/// keep the setup alive while the inputs are used).
struct RefineSetup {
  std::unique_ptr<HeightMapBlocks> height_blocks;
  RefineInputs inputs;
};
RefineSetup make_refine_setup(const io::Dataset& dataset, const model::BuiltModel& model, const RefineConfig& config);

/// Runs the stage; writes into out_dir (created). The model's surfel levels
/// replace config.odometry.local_maps.surfels.cell_sizes_m (local maps must
/// share them). Throws InputError for unreadable inputs.
RefineRunSummary run_refine(const io::Dataset& dataset, const model::BuiltModel& model, RefineRunConfig config,
                            const std::string& out_dir, const RefineRunOptions& options = {});

/// A few lines for the terminal: counts, acceptance, rejection reasons, timing.
std::string refine_summary_text(const RefineRunSummary& summary);

}  // namespace georeg::georef
