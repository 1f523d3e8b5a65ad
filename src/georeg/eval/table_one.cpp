#include "georeg/eval/table_one.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "georeg/common/error.h"
#include "georeg/graph/gnss_input.h"
#include "georeg/io/refined_gnss.h"
#include "georeg/io/tum.h"
#include "georeg/odometry/run_odometry.h"

namespace georeg::eval {
namespace {

namespace fs = std::filesystem;

nlohmann::json read_json_file(const fs::path& p) {
  std::ifstream in(p);
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(p.string(), "", std::string("expected a JSON object: ") + e.what());
  }
}

sensors::Trajectory raw_gnss_world(const fs::path& result, const io::Dataset& ds) {
  if (fs::exists(result / "gnss_raw.tum")) return io::read_tum((result / "gnss_raw.tum").string());
  sensors::Trajectory out;
  for (const auto& g : graph::gnss_to_map(ds, {})) {
    sensors::StampedPose p;
    p.t = g.t;
    p.p = g.p_map + ds.info.origin;
    out.push_back(p);
  }
  return out;
}

LocalMapCounts count_local_maps(const std::vector<io::RefinedGnssRow>& rows, const sensors::Trajectory& truth,
                                const EvalConfig& cfg, std::vector<ErrorSample>& accepted_errors) {
  LocalMapCounts c;
  std::vector<double> ms;
  for (const auto& r : rows) {
    ++c.total;
    if (r.n_hypotheses > 0) ms.push_back(r.search_ms);
    r.accepted ? ++c.accepted : ++c.rejected;
    const auto p = position_at(truth, r.t, cfg.truth_max_gap_s);
    if (!p) {
      ++c.without_truth;
      continue;
    }
    const Eigen::Vector3d e = r.p_world - *p;
    if (r.accepted) {
      accepted_errors.push_back({r.t, e});
      if (!(e.norm() <= cfg.false_accept_m)) ++c.false_accepts;
    } else if (e.allFinite() && e.norm() <= cfg.false_accept_m) {
      ++c.rejected_within;
    }
  }
  c.median_search_ms = odometry::median(ms);
  return c;
}

/// "x, y, z (|mean|)" of the mean error vector, "—" without poses.
std::string mean_cell(const PositionError& e) {
  if (!e.valid()) return "—";
  char b[96];
  std::snprintf(b, sizeof b, "%+.3f, %+.3f, %+.3f (%.3f)", e.mean_m.x(), e.mean_m.y(), e.mean_m.z(), e.mean_m.norm());
  return b;
}

std::string cell(const PositionError& e) {
  if (!e.valid()) return "—";
  char b[64];
  std::snprintf(b, sizeof b, "%.3f", e.rmse_m);
  return b;
}

nlohmann::json error_json(const PositionError& e) {
  auto num = [](double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); };
  return {{"n", e.n},
          {"unmatched", e.unmatched},
          {"rmse_m", num(e.rmse_m)},
          {"rmse_2d_m", num(e.rmse_2d_m)},
          {"max_m", num(e.max_m)},
          {"mean_m", {num(e.mean_m.x()), num(e.mean_m.y()), num(e.mean_m.z())}}};
}

}  // namespace

TableOne evaluate_result(const std::string& result_dir, const io::Dataset& ds, const EvalConfig& cfg,
                         const std::string& name) {
  const fs::path result(result_dir);
  if (!fs::is_directory(result)) throw InputError(result_dir, "", "expected the output folder of `georeg run`");
  if (!ds.truth_trajectory || !ds.truth_scans)
    throw InputError(ds.dir, "truth/", "expected truth/trajectory.tum and truth/scans.tum (a simulated dataset)");
  TableOne t;
  t.name = name.empty() ? result.filename().string() : name;

  // Per-pose errors kept for the report; the columns summarise them.
  const auto errors_of = [&](const sensors::Trajectory& est, const sensors::Trajectory& truth,
                             std::vector<ErrorSample>& keep) {
    keep = position_errors(est, truth, cfg.truth_max_gap_s);
    return summarize(keep, est.size() - keep.size());
  };
  t.raw_gnss = errors_of(raw_gnss_world(result, ds), *ds.truth_trajectory, t.errors.raw_gnss);

  if (fs::exists(result / "refined_gnss.csv")) {
    std::vector<ErrorSample> acc;
    t.local_maps = count_local_maps(io::read_refined_gnss((result / "refined_gnss.csv").string()),
                                    *ds.truth_trajectory, cfg, acc);
    t.refined = summarize(acc, t.local_maps.accepted - acc.size());
    t.errors.refined = std::move(acc);
  } else {
    t.notes.push_back("no refined_gnss.csv: refined GNSS and local maps not evaluated");
  }

  if (fs::exists(result / "trajectory_raw_gnss.tum"))
    t.optimised_raw = errors_of(io::read_tum((result / "trajectory_raw_gnss.tum").string()), *ds.truth_scans,
                                t.errors.optimised_raw);
  else
    t.notes.push_back("no trajectory_raw_gnss.tum: optimisation with raw GNSS not evaluated");

  std::string mode = "refined";
  if (fs::exists(result / "optimize_summary.json")) {
    const nlohmann::json j = read_json_file(result / "optimize_summary.json");
    mode = j.value("trajectory_tum", std::string("refined"));
    if (j.contains("raw_gnss")) t.gnss_rejected = j["raw_gnss"].value("gnss_rejected", std::size_t{0});
    t.seconds.emplace_back("optimize", j.value("seconds", 0.0));
  }
  if (mode == "refined" && fs::exists(result / "trajectory.tum"))
    t.optimised_refined =
        errors_of(io::read_tum((result / "trajectory.tum").string()), *ds.truth_scans, t.errors.optimised_refined);
  else
    t.notes.push_back(mode != "refined" ? "trajectory.tum is the raw-GNSS solution (no accepted local map)"
                                        : "no trajectory.tum: optimisation with refined GNSS not evaluated");

  if (fs::exists(result / "odometry.tum")) {
    try {
      t.odometry_drift =
          odometry::evaluate_drift(io::read_tum((result / "odometry.tum").string()), *ds.truth_scans, cfg.drift);
    } catch (const InputError& e) {
      t.notes.push_back("odometry drift not evaluated: " + std::string(e.what()));
    }
  }

  if (fs::exists(result / "summary.json")) {
    const nlohmann::json j = read_json_file(result / "summary.json");
    if (j.contains("stages")) {
      t.seconds.clear();
      for (const auto& s : j["stages"]) t.seconds.emplace_back(s.value("name", "?"), s.value("seconds", 0.0));
    }
  }
  return t;
}

std::string table_one_markdown(const std::vector<TableOne>& rows, const EvalConfig& cfg) {
  std::ostringstream o;
  char b[512];
  o << "| sequence | raw GNSS [m] | refined GNSS [m] | optimised, raw GNSS [m] | optimised, refined GNSS [m] |\n"
       "|---|---|---|---|---|\n";
  for (const auto& r : rows)
    o << "| " << r.name << " | " << cell(r.raw_gnss) << " | " << cell(r.refined) << " | " << cell(r.optimised_raw)
      << " | " << cell(r.optimised_refined) << " |\n";
  std::snprintf(b, sizeof b,
                "\n| sequence | local maps | accepted | rejected | false accepts (> %.2f m) | rejected within %.2f m "
                "| median search [ms] | odometry drift ATE [%% of path] | RPE [%%] | GNSS rejected (raw mode) |\n"
                "|---|---|---|---|---|---|---|---|---|---|\n",
                cfg.false_accept_m, cfg.false_accept_m);
  o << b;
  for (const auto& r : rows) {
    const auto& m = r.local_maps;
    std::string ate = "—", rpe = "—";
    if (r.odometry_drift) {
      std::snprintf(b, sizeof b, "%.2f", r.odometry_drift->ate_rmse_pct);
      ate = b;
      std::snprintf(b, sizeof b, "%.2f", r.odometry_drift->rpe_translation_pct);
      rpe = b;
    }
    std::snprintf(b, sizeof b, "| %s | %zu | %zu (%.1f %%) | %zu | %zu | %zu | %.0f | %s | %s | %zu |\n",
                  r.name.c_str(), m.total, m.accepted, m.total ? 100.0 * double(m.accepted) / double(m.total) : 0.0,
                  m.rejected, m.false_accepts, m.rejected_within, m.median_search_ms, ate.c_str(), rpe.c_str(),
                  r.gnss_rejected);
    o << b;
  }
  // The part of the error all poses share (DESIGN.md §6 reports RMSE; the mean
  // separates a common bias, e.g. the model's, from scatter).
  o << "\n| sequence | mean error x, y, z (norm) [m]: refined GNSS | optimised, refined GNSS |\n|---|---|---|\n";
  for (const auto& r : rows)
    o << "| " << r.name << " | " << mean_cell(r.refined) << " | " << mean_cell(r.optimised_refined) << " |\n";
  bool any_time = false;
  for (const auto& r : rows) any_time |= !r.seconds.empty();
  if (any_time) {
    o << "\n| sequence | stage timings [s] |\n|---|---|\n";
    for (const auto& r : rows) {
      o << "| " << r.name << " | ";
      for (std::size_t i = 0; i < r.seconds.size(); ++i) {
        std::snprintf(b, sizeof b, "%s%s %.2f", i ? ", " : "", r.seconds[i].first.c_str(), r.seconds[i].second);
        o << b;
      }
      o << " |\n";
    }
  }
  for (const auto& r : rows)
    for (const auto& n : r.notes) o << "\n- " << r.name << ": " << n;
  if (!rows.empty() && !rows.front().notes.empty()) o << "\n";
  return o.str();
}

std::string table_one_json(const TableOne& r, const EvalConfig& cfg) {
  nlohmann::json j;
  j["name"] = r.name;
  j["false_accept_m"] = cfg.false_accept_m;
  j["raw_gnss"] = error_json(r.raw_gnss);
  j["refined_gnss"] = error_json(r.refined);
  j["optimised_raw_gnss"] = error_json(r.optimised_raw);
  j["optimised_refined_gnss"] = error_json(r.optimised_refined);
  const auto& m = r.local_maps;
  j["local_maps"] = {{"total", m.total},
                     {"accepted", m.accepted},
                     {"rejected", m.rejected},
                     {"false_accepts", m.false_accepts},
                     {"rejected_within", m.rejected_within},
                     {"without_truth", m.without_truth},
                     {"median_search_ms", m.median_search_ms}};
  if (r.odometry_drift)
    j["odometry_drift"] = {{"ate_rmse_m", r.odometry_drift->ate_rmse_m},
                           {"ate_rmse_pct", r.odometry_drift->ate_rmse_pct},
                           {"rpe_translation_pct", r.odometry_drift->rpe_translation_pct},
                           {"rpe_rotation_deg_per_m", r.odometry_drift->rpe_rotation_deg_per_m},
                           {"path_length_m", r.odometry_drift->path_length_m}};
  j["gnss_rejected"] = r.gnss_rejected;
  nlohmann::json s = nlohmann::json::object();
  for (const auto& [k, v] : r.seconds) s[k] = v;
  j["seconds"] = s;
  j["notes"] = r.notes;
  return j.dump(2) + "\n";
}

}  // namespace georeg::eval
