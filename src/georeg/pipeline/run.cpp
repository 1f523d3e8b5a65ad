#include "georeg/pipeline/run.h"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "georeg/common/error.h"
#include "georeg/common/log.h"
#include "georeg/common/version.h"
#include "georeg/geo/converter.h"
#include "georeg/geo/srs.h"
#include "georeg/georef/initial_pose.h"
#include "georeg/graph/gnss_input.h"
#include "georeg/io/config.h"
#include "georeg/io/geojson.h"
#include "georeg/io/las.h"
#include "georeg/io/ply.h"
#include "georeg/io/tum.h"

namespace georeg::pipeline {
namespace {

namespace fs = std::filesystem;

double cpu_now() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

/// Times one stage into result.stages.
class StageTimer {
 public:
  StageTimer(RunResult& r, std::string name) : r_(r), name_(std::move(name)), cpu0_(cpu_now()) {}
  ~StageTimer() { r_.stages.push_back({name_, sw_.seconds(), cpu_now() - cpu0_}); }

 private:
  RunResult& r_;
  std::string name_;
  Stopwatch sw_;
  double cpu0_;
};

sensors::Trajectory map_to_world(const sensors::Trajectory& map, const Eigen::Vector3d& origin) {
  sensors::Trajectory w = map;
  for (auto& p : w) p.p += origin;
  return w;
}

}  // namespace

Coverage check_inputs(const io::Dataset& ds, const model::BuiltModel& model, const RunConfig& cfg,
                      const std::string& model_name, std::vector<std::string>* warnings) {
  const geo::GeoConverter conv = georef::model_gnss_converter(ds, model, cfg.stages.refine.geo);
  std::vector<Eigen::Vector3d> fixes;
  fixes.reserve(ds.gnss.size());
  for (const auto& f : ds.gnss) {
    if (f.status == sensors::GnssStatus::kNoFix) continue;
    fixes.push_back(conv.to_world(f.lat_deg, f.lon_deg, f.alt_m) - model.origin);
  }
  if (ds.attitude.empty()) {
    const std::string w = ds.dir + "/attitude.csv: missing or empty; the grid search needs the attitude for its "
                                   "initial orientation ([P] III-C), so every local map will be rejected";
    spdlog::warn("{}", w);
    if (warnings) warnings->push_back(w);
  }
  const Coverage c = model_coverage(fixes, model.bounds_map, cfg.coverage);
  const std::string w = require_coverage(c, model.bounds_map, cfg.coverage, model_name);
  if (!w.empty()) {
    spdlog::warn("{}", w);
    if (warnings) warnings->push_back(w);
  }
  return c;
}

RunResult run_pipeline(const io::Dataset& ds, const model::BuiltModel& model, const std::string& model_name,
                       const RunConfig& cfg, const std::string& out, const RunOptions& opt) {
  Stopwatch total;
  RunResult r;
  {
    StageTimer t(r, "checks");
    r.coverage = check_inputs(ds, model, cfg, model_name, &r.warnings);
  }
  fs::create_directories(out);
  {
    StageTimer t(r, "odometry+refine");
    georef::RefineRunOptions ro;
    ro.quiet = opt.quiet;
    ro.max_scans = opt.max_scans;
    ro.rerun_odometry = true;  // a run never mixes in an earlier run's odometry
    r.refine = georef::run_refine(ds, model, cfg.stages, out, ro);
    for (const auto& f : r.refine.files) r.files.push_back(f);
  }
  {
    StageTimer t(r, "optimize");
    r.optimize = graph::run_optimize(ds, out, cfg.optimize);
    graph::write_optimize_outputs(r.optimize, out);
    for (const char* f : {"trajectory.tum", "trajectory_raw_gnss.tum", "optimize_summary.json"})
      if (fs::exists(fs::path(out) / f)) r.files.push_back(out + "/" + f);
    for (const auto& w : r.optimize.warnings) r.warnings.push_back("optimize: " + w);
  }
  {
    StageTimer t(r, "trajectory outputs");
    // Raw fixes as body positions in the world CRS (what the graph uses).
    sensors::Trajectory raw;
    for (const auto& g : graph::gnss_to_map(ds, cfg.optimize.gnss_input)) {
      sensors::StampedPose p;
      p.t = g.t;
      p.p = g.p_map + ds.info.origin;
      raw.push_back(p);
    }
    io::write_tum(out + "/gnss_raw.tum", raw);
    r.files.push_back(out + "/gnss_raw.tum");
    // trajectory.geojson from the final trajectory (world CRS -> EPSG:4326).
    const geo::GeoConverter conv(r.optimize.crs, cfg.stages.refine.geo);
    const sensors::Trajectory world = map_to_world(r.optimize.best().trajectory, r.optimize.origin);
    std::vector<io::GeoVertex> v;
    v.reserve(world.size());
    for (const auto& p : world) {
      const geo::Geodetic g = conv.to_geodetic(p.p);
      v.push_back({p.t, g.lon_deg, g.lat_deg, g.h_m});
    }
    if (v.size() >= 2) {
      io::write_trajectory_geojson(out + "/trajectory.geojson", v,
                                   std::string("georeg trajectory (") + (r.optimize.refined ? "refined" : "raw") +
                                       " GNSS)",
                                   r.optimize.crs);
      r.files.push_back(out + "/trajectory.geojson");
    }
  }
  if (opt.write_map) {
    StageTimer t(r, "map");
    Progress progress("map", ds.num_scans(), opt.quiet);
    std::vector<Eigen::Vector3f> origins;
    const sensors::PointCloud map = build_georeferenced_map(
        ds, r.optimize.best().trajectory, cfg.map, &r.map,
        [&](std::size_t done, std::size_t) { progress.update(done); }, cfg.changes.enabled ? &origins : nullptr);
    progress.finish();
    io::LasWriteOptions lo;
    lo.wkt = model.crs_wkt;
    try {
      lo.epsg = geo::parse_srs_name(r.optimize.crs, "optimize_summary.json").horizontal_epsg;
    } catch (const InputError&) {
      lo.epsg = 0;  // WKT only
    }
    if (!map.empty()) {
      io::write_las_cloud(out + "/map.las", map, r.optimize.origin, lo);
      io::write_map_ply(out + "/map.ply", map, {r.optimize.origin, r.optimize.crs});
      r.files.push_back(out + "/map.las");
      r.files.push_back(out + "/map.ply");
    } else {
      r.warnings.push_back("map: no points (every scan empty or without an optimised pose)");
    }
    if (cfg.changes.enabled && !map.empty()) {
      StageTimer tc(r, "changes");
      // The map's frame (optimize origin) moved into the model's.
      sensors::PointCloud in_model = map;
      const Eigen::Vector3f shift = (r.optimize.origin - model.origin).cast<float>();
      for (auto& p : in_model.xyz) p += shift;
      for (auto& o : origins) o += shift;
      r.change_regions = find_changes(in_model, origins, model.height_map, cfg.changes, &r.changes);
      // Regions back into the map frame of every other output.
      const Eigen::Vector2d back = -shift.head<2>().cast<double>();
      for (auto& c : r.change_regions) {
        c.centroid += back;
        for (auto& v : c.hull) v += back;
        c.mean_model_height_m -= shift.z();
        c.mean_map_height_m -= shift.z();
      }
      const geo::GeoConverter conv(r.optimize.crs, cfg.stages.refine.geo);
      std::vector<io::GeoRegion> regions;
      for (const auto& c : r.change_regions) {
        io::GeoRegion g;
        for (const auto& v : c.hull) {
          const Eigen::Vector3d world = Eigen::Vector3d(v.x(), v.y(), c.mean_model_height_m) + r.optimize.origin;
          const geo::Geodetic q = conv.to_geodetic(world);
          g.ring.push_back({0.0, q.lon_deg, q.lat_deg, q.h_m});
        }
        if (g.ring.size() < 3) continue;
        g.strings = {{"kind", change_kind_name(c.kind)}};
        g.numbers = {{"area_m2", c.area_m2},
                     {"cells", double(c.cells)},
                     {"mean_dz_m", c.mean_dz_m},
                     {"max_abs_dz_m", c.max_abs_dz_m},
                     {"mean_model_height_m", c.mean_model_height_m + r.optimize.origin.z()},
                     {"mean_map_height_m", c.mean_map_height_m + r.optimize.origin.z()}};
        regions.push_back(std::move(g));
      }
      io::write_regions_geojson(out + "/changes.geojson", regions);
      r.files.push_back(out + "/changes.geojson");
    }
  }
  r.seconds = total.seconds();
  return r;
}

std::string run_summary_json(const RunResult& r, const RunConfig& cfg, const std::string& data_dir,
                             const std::string& model_name) {
  nlohmann::json j;
  j["georeg_version"] = kVersion;
  j["dataset"] = data_dir;
  j["model"] = model_name;
  j["crs"] = r.optimize.crs;
  j["origin"] = {r.optimize.origin.x(), r.optimize.origin.y(), r.optimize.origin.z()};
  j["coverage"] = {{"gnss_fixes", r.coverage.fixes}, {"over_model", r.coverage.inside}};
  const auto& o = r.refine.odometry;
  j["odometry"] = {{"scans", o.scans},           {"processed", o.processed},
                   {"keyframes", o.keyframes},   {"local_maps", o.local_maps},
                   {"path_length_m", o.path_length_m}, {"median_scan_ms", o.median_scan_ms}};
  j["refine"] = {{"local_maps", r.refine.rows.size()},
                 {"accepted", r.refine.accepted},
                 {"accepted_backward", r.refine.accepted_backward},
                 {"median_search_ms", r.refine.median_search_ms}};
  j["optimize"] = {{"trajectory_tum", r.optimize.refined ? "refined" : "raw_gnss"},
                   {"gnss_rejected_raw_mode", r.optimize.raw ? r.optimize.raw->gnss_rejected : 0}};
  j["map"] = {{"scans_used", r.map.scans_used},     {"points_in", r.map.points_in},
              {"points_out", r.map.points_out},     {"points_cropped", r.map.points_cropped},
              {"points_non_finite", r.map.points_non_finite}, {"voxel_m", cfg.map.voxel_m}};
  nlohmann::json regions = nlohmann::json::array();
  for (const auto& c : r.change_regions)
    regions.push_back({{"kind", change_kind_name(c.kind)}, {"area_m2", c.area_m2}, {"mean_dz_m", c.mean_dz_m},
                       {"centroid_world", {c.centroid.x() + r.optimize.origin.x(), c.centroid.y() + r.optimize.origin.y()}}});
  j["changes"] = {{"cells_compared", r.changes.cells_compared}, {"cells_above_model", r.changes.cells_above},
                  {"cells_below_model", r.changes.cells_below}, {"regions", regions},
                  {"regions_dropped_small", r.changes.regions_dropped_small}};
  nlohmann::json stages = nlohmann::json::array();
  for (const auto& s : r.stages) stages.push_back({{"name", s.name}, {"seconds", s.seconds}, {"cpu_seconds", s.cpu_seconds}});
  j["stages"] = stages;
  j["seconds"] = r.seconds;
  j["files"] = r.files;
  j["warnings"] = r.warnings;
  j["config_yaml"] = io::dump_config(cfg);
  return j.dump(2) + "\n";
}

std::string run_summary_text(const RunResult& r) {
  std::ostringstream s;
  s << georef::refine_summary_text(r.refine) << graph::optimize_summary_text(r.optimize);
  char b[256];
  std::snprintf(b, sizeof b, "map: %zu points from %zu scans\n", r.map.points_out, r.map.scans_used);
  s << b;
  std::size_t above = 0, below = 0;
  for (const auto& c : r.change_regions) (c.kind == ChangeKind::kAboveModel ? above : below) += 1;
  std::snprintf(b, sizeof b, "changes: %zu regions where the map stands above the model, %zu where it sees below it\n",
                above, below);
  s << b << "stages:";
  for (const auto& st : r.stages) {
    std::snprintf(b, sizeof b, " %s %.1f s,", st.name.c_str(), st.seconds);
    s << b;
  }
  std::snprintf(b, sizeof b, " total %.1f s\n", r.seconds);
  s << b;
  for (const auto& w : r.warnings) s << "warning: " << w << "\n";
  return s.str();
}

}  // namespace georeg::pipeline
