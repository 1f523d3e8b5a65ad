#include "georeg/georef/refine_run.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>

#include "georeg/common/error.h"
#include "georeg/common/log.h"
#include "georeg/geo/converter.h"
#include "georeg/odometry/output.h"

namespace georeg::georef {

geo::GeoConverter model_gnss_converter(const io::Dataset& ds, const model::BuiltModel& model,
                                       const geo::GeoConfig& config) {
  // A model CRS given only as WKT (e.g. from ALS files) that the converter
  // cannot name falls back to the dataset's.
  try {
    return geo::GeoConverter(model.crs, config);
  } catch (const InputError& e) {
    spdlog::warn("model CRS not usable for GNSS ({}); using the dataset's {}", e.message(), ds.info.crs);
    return geo::GeoConverter(ds.info.crs, config);
  }
}

RefineSetup make_refine_setup(const io::Dataset& ds, const model::BuiltModel& model, const RefineConfig& cfg) {
  // GNSS goes into the model's CRS.
  const geo::GeoConverter conv = model_gnss_converter(ds, model, cfg.geo);
  RefineSetup setup;
  setup.height_blocks = std::make_unique<HeightMapBlocks>(height_map_blocks(model.height_map));
  RefineInputs& in = setup.inputs;
  in.model_surfels = &model.surfels;
  in.height_map = &model.height_map;
  in.height_blocks = setup.height_blocks.get();
  in.origin = model.origin;
  in.attitude = ds.attitude;
  in.has_magnetometer = ds.info.attitude.has_magnetometer;
  in.fixes = gnss_to_map_fixes(ds.gnss, conv, model.origin, ds.info.gnss.lever_arm_m, ds.attitude,
                               cfg.max_attitude_gap_s);
  const geo::Geodetic c = conv.to_geodetic(model.origin + model.bounds_map.center());
  in.meridian_convergence_rad = conv.meridian_convergence(c.lat_deg, c.lon_deg);
  return setup;
}

RefineRunSummary run_refine(const io::Dataset& ds, const model::BuiltModel& model, RefineRunConfig cfg,
                            const std::string& out_dir, const RefineRunOptions& options) {
  RefineRunSummary sum;
  if (ds.info.crs != model.crs && model.crs.size() < 64)
    spdlog::warn("dataset CRS '{}' differs from the model's '{}': GNSS is converted to the model's", ds.info.crs,
                 model.crs);
  // Local maps must share the model's surfel levels to be registered against it.
  cfg.odometry.local_maps.surfels.cell_sizes_m = model.surfels.config().cell_sizes_m;

  const RefineSetup setup = make_refine_setup(ds, model, cfg.refine);
  RefineInputs in = setup.inputs;
  spdlog::info("refine: {} GNSS fixes in the model frame, {} attitude samples, magnetometer {}", in.fixes.size(),
               in.attitude.size(), in.has_magnetometer ? "yes" : "no (yaw searched)");

  std::filesystem::create_directories(out_dir);
  const std::string tum = out_dir + "/odometry.tum";
  sum.reused_odometry = !options.rerun_odometry && std::filesystem::exists(tum);
  odometry::RunOptions opt;
  opt.quiet = true;  // our own progress line below
  opt.max_scans = options.max_scans;
  std::unique_ptr<odometry::OdometryWriter> writer;
  if (sum.reused_odometry) {
    opt.external_tum = tum;  // the same local-map code path, poses from the earlier run
    spdlog::info("refine: reusing {} (local maps rebuilt from its poses)", tum);
  } else {
    writer = std::make_unique<odometry::OdometryWriter>(out_dir);
  }
  std::vector<HypothesisRecord> hyps;
  Progress progress("refine", options.max_scans ? std::min(options.max_scans, ds.num_scans()) : ds.num_scans(),
                    options.quiet);
  std::size_t scans = 0;
  std::vector<double> ms;
  BackwardTrack backward(cfg.refine);  // RefineConfig::track_backward
  odometry::RunCallbacks cb;
  cb.on_scan = [&](const odometry::ScanOdometry& o) {
    if (writer) writer->write_scan(o);
    progress.update(++scans);
  };
  cb.on_local_map = [&](odometry::LocalMap&& m) {
    if (writer) writer->write_local_map(m);
    LocalMapRefinement r = refine_local_map(m, in, cfg.refine, options.debug_hypotheses);
    spdlog::debug("local map {} t {:.2f}: {} s_W {:.3f} kappa {:.1f}/{:.1f} {} hyps {:.0f} ms {}", m.id, m.t_ref,
                  r.row.accepted ? "accepted" : "rejected", r.row.score, r.row.kappa_local, r.row.kappa_model,
                  r.row.n_hypotheses, r.row.search_ms, r.row.reason);
    if (!sum.rows.empty() && !(r.row.t > sum.rows.back().t)) {
      spdlog::warn("local map {} at t = {} does not come after the previous one: skipped", m.id, r.row.t);
      return;
    }
    if (r.row.accepted) {
      ++sum.accepted;
      in.tracked_yaw_map_odom = yaw_of(r.T_map_odom.linear());  // RefineConfig::track_yaw
      in.tracked_map_odom = std::pair{r.row.t, r.T_map_odom};    // RefineConfig::track_position
      for (std::size_t i : backward.accepted(r)) {  // earlier maps this one vouches for
        io::RefinedGnssRow& old = sum.rows[i];
        spdlog::debug("local map at t {:.2f} accepted by the later one at t {:.2f}", old.t, r.row.t);
        old.accepted = true;
        old.reason.clear();
        ++sum.accepted;
        ++sum.accepted_backward;
      }
    } else {
      backward.rejected(sum.rows.size(), r, m.center_odom);
    }
    if (r.row.n_hypotheses > 0) ms.push_back(r.row.search_ms);
    sum.rows.push_back(std::move(r.row));
    for (auto& h : r.hypotheses) hyps.push_back(h);
  };
  sum.odometry = odometry::run_odometry(ds, cfg.odometry, opt, cb);
  progress.finish();
  if (writer) {
    writer->close();
    std::ofstream(out_dir + "/odometry_summary.json") << odometry::summary_json(sum.odometry);
    sum.files.push_back(out_dir + "/odometry.tum");
  }
  io::write_refined_gnss(out_dir + "/refined_gnss.csv", sum.rows);
  sum.files.push_back(out_dir + "/refined_gnss.csv");
  if (options.debug_hypotheses) {
    write_hypotheses_csv(out_dir + "/refine_hypotheses.csv", hyps);
    sum.files.push_back(out_dir + "/refine_hypotheses.csv");
  }
  sum.median_search_ms = odometry::median(ms);
  return sum;
}

std::string refine_summary_text(const RefineRunSummary& s) {
  std::map<std::string, std::size_t> reasons;
  for (const auto& r : s.rows) {
    if (r.accepted) continue;
    // Group by the reason's text before its figures.
    reasons[r.reason.substr(0, r.reason.find_first_of(":(0123456789"))]++;
  }
  std::string out;
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "local maps: %zu, accepted %zu (%.1f %%; %zu by a later map), median search %.0f ms per local map%s\n",
                s.rows.size(), s.accepted, s.rows.empty() ? 0.0 : 100.0 * double(s.accepted) / double(s.rows.size()),
                s.accepted_backward, s.median_search_ms, s.reused_odometry ? " (odometry.tum reused)" : "");
  out += buf;
  for (const auto& [why, n] : reasons) {
    std::snprintf(buf, sizeof buf, "  rejected %zu: %s\n", n, why.c_str());
    out += buf;
  }
  for (const auto& f : s.files) out += "wrote " + f + "\n";
  return out;
}

}  // namespace georeg::georef
