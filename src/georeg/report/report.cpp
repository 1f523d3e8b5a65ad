#include "georeg/report/report.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

#include "georeg/common/error.h"
#include "georeg/common/markup.h"
#include "georeg/io/refined_gnss.h"
#include "georeg/io/tum.h"
#include "georeg/pipeline/georeferenced_map.h"
#include "georeg/report/png.h"
#include "georeg/common/version.h"

namespace georeg::report {
namespace {

namespace fs = std::filesystem;

constexpr Rgb kRawColour{230, 120, 20}, kRefinedColour{40, 170, 60}, kOptRawColour{150, 60, 170},
    kOptRefinedColour{30, 90, 200};
constexpr std::size_t kMaxTrajectoryVertices = 5000;  // the drawn line, decimated beyond

std::string report_fixed(double v, int decimals) {
  if (!std::isfinite(v)) return "—";
  char b[48];
  std::snprintf(b, sizeof b, "%.*f", decimals, v);
  return b;
}

nlohmann::json report_read_json(const fs::path& p) {
  std::ifstream f(p);
  try {
    return nlohmann::json::parse(f);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(p.string(), "", std::string("expected a JSON object: ") + e.what());
  }
}

std::vector<Eigen::Vector2d> report_xy(const sensors::Trajectory& tr, std::size_t max_vertices) {
  std::vector<Eigen::Vector2d> out;
  const std::size_t step = std::max<std::size_t>(1, tr.size() / std::max<std::size_t>(max_vertices, 1));
  for (std::size_t i = 0; i < tr.size(); i += step) out.push_back(tr[i].p.head<2>());
  return out;
}

/// Position of the trajectory pose nearest in time to t (NaN when empty).
Eigen::Vector2d report_position_at(const sensors::Trajectory& tr, double t) {
  if (tr.empty()) return Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
  const auto it = std::lower_bound(tr.begin(), tr.end(), t,
                                   [](const sensors::StampedPose& p, double x) { return p.t < x; });
  if (it == tr.begin()) return it->p.head<2>();
  if (it == tr.end()) return tr.back().p.head<2>();
  const auto prev = std::prev(it);
  return (t - prev->t <= it->t - t ? prev : it)->p.head<2>();
}

Series report_series(const std::string& name, Rgb c, const std::vector<eval::ErrorSample>& e, bool markers) {
  Series s;
  s.name = name;
  s.colour = c;
  s.markers = markers;
  for (const auto& x : e) {
    s.t.push_back(x.t);
    s.value.push_back(x.error.norm());
  }
  return s;
}

/// Map points (world xy) placed with the poses of `tum` (world CRS).
std::vector<Eigen::Vector2d> report_overlay(const io::Dataset& ds, const fs::path& tum, const ReportConfig& cfg) {
  sensors::Trajectory poses = io::read_tum(tum.string());
  for (auto& p : poses) p.p -= ds.info.origin;
  pipeline::MapConfig mc;
  mc.scan_stride = cfg.map_scan_stride;
  mc.voxel_m = cfg.map_voxel_m;
  const sensors::PointCloud map = pipeline::build_georeferenced_map(ds, poses, mc);
  std::vector<Eigen::Vector2d> out;
  out.reserve(map.size());
  for (std::size_t i = 0; i < map.size(); ++i) {
    if (cfg.building_points_only && map.has_label() &&
        map.label[i] != static_cast<std::uint8_t>(sensors::Label::kBuilding))
      continue;
    out.push_back(map.xyz[i].cast<double>().head<2>() + ds.info.origin.head<2>());
  }
  return out;
}

std::string report_img(const std::string& png_bytes, const std::string& alt) {
  return "<img src=\"data:image/png;base64," + base64(png_bytes) + "\" alt=\"" + html_escape(alt) + "\">";
}

std::string report_error_row(const std::string& what, const eval::PositionError& e) {
  return "<tr><td>" + html_escape(what) + "</td><td>" + (e.valid() ? report_fixed(e.rmse_m, 3) : "—") + "</td><td>" +
         (e.valid() ? report_fixed(e.rmse_2d_m, 3) : "—") + "</td><td>" + (e.valid() ? report_fixed(e.max_m, 3) : "—") +
         "</td><td>" + std::to_string(e.n) + "</td></tr>\n";
}

std::string report_now_utc() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char b[32];
  std::strftime(b, sizeof b, "%Y-%m-%d %H:%M UTC", &tm);
  return b;
}

}  // namespace

std::string html_escape(const std::string& s) { return markup_escape(s); }

ReportOutput write_report(const ReportInputs& in, const ReportConfig& cfg) {
  const fs::path result(in.result_dir);
  if (!fs::is_directory(result)) throw InputError(in.result_dir, "", "expected the output folder of `georeg run`");
  if (!fs::exists(result / "summary.json") && !fs::exists(result / "trajectory.tum"))
    throw InputError(in.result_dir, "summary.json",
                     "expected the output folder of `georeg run` (neither summary.json nor trajectory.tum found)");
  ReportOutput out;
  out.html = in.out_html.empty() ? (result / "report.html").string() : in.out_html;
  if (fs::path(out.html).has_parent_path()) fs::create_directories(fs::path(out.html).parent_path());
  fs::path stem = fs::path(out.html);
  stem.replace_extension();
  const std::string name = in.name.empty() ? fs::absolute(result).filename().string() : in.name;

  // Run summary (stages, inputs).
  nlohmann::json summary = nlohmann::json::object();
  std::vector<std::pair<std::string, double>> stages;
  if (fs::exists(result / "summary.json")) {
    summary = report_read_json(result / "summary.json");
    if (summary.contains("stages"))
      for (const auto& s : summary["stages"]) stages.emplace_back(s.value("name", "?"), s.value("seconds", 0.0));
  } else {
    out.notes.push_back("no summary.json: no stage timings");
  }

  // Table I against the truth of a simulated dataset.
  std::optional<eval::TableOne> t1;
  if (in.dataset && in.dataset->truth_trajectory && in.dataset->truth_scans) {
    t1 = eval::evaluate_result(in.result_dir, *in.dataset, cfg.eval, name);
    for (const auto& n : t1->notes) out.notes.push_back(n);
  } else {
    out.notes.push_back(in.dataset ? "the dataset has no truth/ (not simulated): no Table I, no error over time"
                                   : "no dataset: no Table I, no error over time, no overlay maps");
  }
  out.has_table_one = t1.has_value();

  sensors::Trajectory trajectory, trajectory_raw;
  if (fs::exists(result / "trajectory.tum")) trajectory = io::read_tum((result / "trajectory.tum").string());
  if (fs::exists(result / "trajectory_raw_gnss.tum"))
    trajectory_raw = io::read_tum((result / "trajectory_raw_gnss.tum").string());
  std::vector<io::RefinedGnssRow> rows;
  if (fs::exists(result / "refined_gnss.csv")) rows = io::read_refined_gnss((result / "refined_gnss.csv").string());
  else out.notes.push_back("no refined_gnss.csv: no local maps marked");

  // Figure 1: position error over time.
  std::vector<Series> series;
  if (t1) {
    series.push_back(report_series("RAW GNSS", kRawColour, t1->errors.raw_gnss, false));
    series.push_back(report_series("OPTIMISED, RAW GNSS", kOptRawColour, t1->errors.optimised_raw, false));
    series.push_back(report_series("OPTIMISED, REFINED GNSS", kOptRefinedColour, t1->errors.optimised_refined, false));
    series.push_back(report_series("REFINED GNSS", kRefinedColour, t1->errors.refined, true));
  }
  const Image err = error_over_time(series, "POSITION ERROR: " + name, cfg.figures);

  // Figure 2: top-down view.
  TopDownInputs td;
  if (in.model) {
    td.height_map = &in.model->height_map;
    td.model_origin = in.model->origin;
  } else {
    out.notes.push_back("no model: the top-down view has no height map");
  }
  td.trajectory = report_xy(trajectory.empty() ? trajectory_raw : trajectory, kMaxTrajectoryVertices);
  for (const auto& r : rows) {
    const Eigen::Vector2d p = r.p_world.head<2>().allFinite() ? Eigen::Vector2d(r.p_world.head<2>())
                                                                : report_position_at(trajectory, r.t);
    if (!p.allFinite()) continue;
    (r.accepted ? td.accepted : td.rejected).push_back(p);
  }
  if (in.dataset && in.dataset->num_scans() > 0) {
    if (!trajectory_raw.empty())
      td.points.push_back({"MAP, RAW GNSS", kRawColour, report_overlay(*in.dataset, result / "trajectory_raw_gnss.tum", cfg)});
    if (!trajectory.empty())
      td.points.push_back({"MAP, REFINED GNSS", kOptRefinedColour, report_overlay(*in.dataset, result / "trajectory.tum", cfg)});
  } else if (in.dataset) {
    out.notes.push_back("the dataset has no scans: no overlay maps");
  }
  Eigen::Vector4d extent = Eigen::Vector4d::Zero();
  const Image top = top_down(td, cfg.figures, &extent);

  // Figure 3: timing.
  const Image timing = timing_chart(stages, cfg.figures);

  const std::string err_png = encode_png(err), top_png = encode_png(top), timing_png = encode_png(timing);
  for (const auto& [suffix, bytes] : {std::pair{"_error.png", &err_png}, std::pair{"_topdown.png", &top_png},
                                      std::pair{"_timing.png", &timing_png}}) {
    const std::string path = stem.string() + suffix;
    std::ofstream f(path, std::ios::binary);
    f.write(bytes->data(), static_cast<std::streamsize>(bytes->size()));
    if (!f) throw InputError(path, "", "cannot write the PNG file");
    out.pngs.push_back(path);
  }

  // The HTML.
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>georeg report: "
    << html_escape(name) << "</title>\n<style>\n"
    << "body{font-family:sans-serif;max-width:1120px;margin:1em auto;padding:0 1em;color:#222}\n"
    << "table{border-collapse:collapse;margin:.5em 0}td,th{border:1px solid #bbb;padding:3px 8px;text-align:right}\n"
    << "th{background:#eee}td:first-child,th:first-child{text-align:left}img{max-width:100%;border:1px solid #ccc}\n"
    << ".small{color:#555;font-size:90%}li.note{color:#9a4a00}\n</style>\n</head>\n<body data-images-ok=\"pending\">\n";
  h << "<h1>georeg report: " << html_escape(name) << "</h1>\n<p class=\"small\">result folder <code>"
    << html_escape(fs::absolute(result).string()) << "</code>";
  if (summary.contains("dataset")) h << "; dataset <code>" << html_escape(summary.value("dataset", "")) << "</code>";
  if (summary.contains("model")) h << "; model <code>" << html_escape(summary.value("model", "")) << "</code>";
  if (summary.contains("crs")) h << "; CRS " << html_escape(summary.value("crs", ""));
  h << "; georeg " << html_escape(kVersion) << "; written " << report_now_utc() << "</p>\n";

  h << "<h2>Table I</h2>\n";
  if (t1) {
    h << "<p>RMSE against the ground truth ([P] Table I; raw and refined GNSS at their stamps, the optimised "
         "trajectories at the scan stamps).</p>\n<table>\n<tr><th>sequence "
      << html_escape(name) << "</th><th>RMSE 3D [m]</th><th>RMSE horizontal [m]</th><th>max [m]</th><th>poses</th></tr>\n"
      << report_error_row("raw GNSS", t1->raw_gnss) << report_error_row("refined GNSS", t1->refined)
      << report_error_row("optimised, raw GNSS", t1->optimised_raw)
      << report_error_row("optimised, refined GNSS", t1->optimised_refined) << "</table>\n";
    const auto& lm = t1->local_maps;
    h << "<p>Local maps: " << lm.total << ", accepted " << lm.accepted << ", rejected " << lm.rejected
      << ", false accepts (&gt; " << report_fixed(cfg.eval.false_accept_m, 2) << " m) " << lm.false_accepts
      << ", rejected although within it " << lm.rejected_within << "; raw-mode GNSS fixes rejected by the gate "
      << t1->gnss_rejected << ".";
    if (t1->odometry_drift)
      h << " Odometry drift: ATE " << report_fixed(t1->odometry_drift->ate_rmse_pct, 3) << " % of the path.";
    h << "</p>\n";
  } else {
    h << "<p>Not available (see the notes).</p>\n";
  }
  h << "<h2>Position error over time</h2>\n" << report_img(err_png, "position error over time") << "\n"
    << "<p class=\"small\">3D error against the truth, log scale: raw GNSS (orange), refined GNSS of accepted local "
       "maps (green dots), optimised with raw GNSS (purple) and with refined GNSS (blue). File <code>"
    << html_escape(fs::path(out.pngs[0]).filename().string()) << "</code>.</p>\n";
  h << "<h2>Top-down view</h2>\n" << report_img(top_png, "top-down view") << "\n"
    << "<p class=\"small\">Model height map coloured by height (like [P] Fig. 5), map points ("
    << (cfg.building_points_only ? "building-labelled, " : "") << "every " << cfg.map_scan_stride
    << "th scan) placed with the raw-GNSS optimisation (orange) and with the refined-GNSS optimisation (blue), the "
       "trajectory (black), accepted (green) and rejected (red) local maps. World CRS extent x "
    << report_fixed(extent[0], 1) << "–" << report_fixed(extent[2], 1) << ", y " << report_fixed(extent[1], 1) << "–"
    << report_fixed(extent[3], 1) << " m, north up. File <code>"
    << html_escape(fs::path(out.pngs[1]).filename().string()) << "</code>.</p>\n";
  if (!rows.empty()) {
    h << "<table>\n<tr><th>local map stamp [s]</th><th>accepted</th><th>s_W</th><th>hypotheses</th><th>search "
         "[ms]</th><th>reason</th></tr>\n";
    for (const auto& r : rows)
      h << "<tr><td>" << report_fixed(r.t, 2) << "</td><td>" << (r.accepted ? "yes" : "no") << "</td><td>"
        << report_fixed(r.score, 3) << "</td><td>" << r.n_hypotheses << "</td><td>" << report_fixed(r.search_ms, 0)
        << "</td><td>" << html_escape(r.reason) << "</td></tr>\n";
    h << "</table>\n";
  }
  h << "<h2>Timing</h2>\n" << report_img(timing_png, "time per stage") << "\n";
  if (!stages.empty()) {
    h << "<table>\n<tr><th>stage</th><th>seconds</th></tr>\n";
    for (const auto& [s, sec] : stages)
      h << "<tr><td>" << html_escape(s) << "</td><td>" << report_fixed(sec, 2) << "</td></tr>\n";
    h << "</table>\n";
  }
  if (!out.notes.empty()) {
    h << "<h2>Notes</h2>\n<ul>\n";
    for (const auto& n : out.notes) h << "<li class=\"note\">" << html_escape(n) << "</li>\n";
    h << "</ul>\n";
  }
  // For automated checks (headless browser): how many images decoded.
  h << "<script>\nwindow.addEventListener('load', function () {\n"
       "  var imgs = Array.prototype.slice.call(document.images);\n"
       "  var ok = imgs.filter(function (i) { return i.complete && i.naturalWidth > 0; }).length;\n"
       "  document.body.setAttribute('data-images-ok', ok + '/' + imgs.length);\n});\n</script>\n</body>\n</html>\n";
  std::ofstream f(out.html);
  f << h.str();
  if (!f) throw InputError(out.html, "", "cannot write the report");
  return out;
}

}  // namespace georeg::report
