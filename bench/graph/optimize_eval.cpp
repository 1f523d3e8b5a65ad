// Evaluation of `georeg optimize` on a simulated dataset (DESIGN.md §6, [P]
// Table I): position RMSE at the scan stamps of OUT/trajectory.tum (refined
// GNSS) and OUT/trajectory_raw_gnss.tum (raw GNSS only) against
// truth/scans.tum, and of the raw GNSS itself (body positions, lever arm
// removed, at the GNSS stamps) against truth/trajectory.tum; the gate's
// rejections against the simulator's outlier flags (truth/gnss_truth.csv).
//
//   georeg_optimize_eval --data DIR --out OUT [--name NAME] [--run 1 [--config OPTIMIZE.yaml]]
// prints one markdown table row. With --run 1 it first runs the stage
// (graph::run_optimize on OUT's odometry outputs, as `georeg optimize` does
// once they exist) and writes its outputs, so the figures can be made without
// the whole CLI.
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>

#include "georeg/common/error.h"
#include "georeg/graph/gnss_input.h"
#include "georeg/graph/optimize.h"
#include "georeg/io/config.h"
#include "georeg/io/csv.h"
#include "georeg/io/dataset.h"
#include "georeg/io/tum.h"

namespace {

namespace fs = std::filesystem;
using georeg::sensors::Trajectory;

/// Linear interpolation of positions; false outside the trajectory.
bool position_at(const Trajectory& tr, double t, Eigen::Vector3d& p) {
  if (tr.empty() || t < tr.front().t || t > tr.back().t) return false;
  auto it = std::lower_bound(tr.begin(), tr.end(), t, [](const auto& s, double x) { return s.t < x; });
  if (it == tr.begin()) {
    p = it->p;
    return true;
  }
  const auto& a = *(it - 1);
  const auto& b = *it;
  const double s = (t - a.t) / (b.t - a.t);
  p = a.p + s * (b.p - a.p);
  return true;
}

struct Rmse {
  double rmse = std::nan(""), max = 0.0;
  std::size_t n = 0;
};

Rmse rmse_at(const Trajectory& est, const Trajectory& truth) {
  Rmse r;
  double s = 0.0;
  for (const auto& e : est) {
    Eigen::Vector3d p;
    if (!position_at(truth, e.t, p)) continue;
    const double d = (e.p - p).norm();
    s += d * d;
    r.max = std::max(r.max, d);
    ++r.n;
  }
  if (r.n > 0) r.rmse = std::sqrt(s / static_cast<double>(r.n));
  return r;
}

std::string fmt(const Rmse& r) {
  if (r.n == 0) return "—";
  char b[64];
  std::snprintf(b, sizeof b, "%.3f (max %.2f)", r.rmse, r.max);
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  std::string data, out, name, run, config;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i];
    if (k == "--data") data = argv[i + 1];
    else if (k == "--out") out = argv[i + 1];
    else if (k == "--name") name = argv[i + 1];
    else if (k == "--run") run = argv[i + 1];
    else if (k == "--config") config = argv[i + 1];
  }
  if (data.empty() || out.empty()) {
    std::fprintf(stderr, "usage: georeg_optimize_eval --data DIR --out OUT [--name NAME]\n");
    return 2;
  }
  try {
    const georeg::io::Dataset ds = georeg::io::open_dataset(data);
    if (run == "1") {
      georeg::graph::OptimizeConfig cfg;
      if (!config.empty()) georeg::io::load_config_file(config, cfg);
      const georeg::graph::OptimizeRun r = georeg::graph::run_optimize(ds, out, cfg);
      georeg::graph::write_optimize_outputs(r, out);
      std::fprintf(stderr, "%s", georeg::graph::optimize_summary_text(r).c_str());
    }
    if (!ds.truth_scans || !ds.truth_trajectory) {
      std::fprintf(stderr, "%s has no truth/scans.tum and truth/trajectory.tum\n", data.c_str());
      return 2;
    }
    // Truth in the world CRS; the GNSS inputs are map-frame body positions.
    Trajectory gnss_world;
    for (const auto& g : georeg::graph::gnss_to_map(ds, {})) {
      georeg::sensors::StampedPose p;
      p.t = g.t;
      p.p = g.p_map + ds.info.origin;
      gnss_world.push_back(p);
    }
    const Rmse raw_gnss = rmse_at(gnss_world, *ds.truth_trajectory);
    const fs::path o(out);
    Rmse opt_raw, opt_ref;
    if (fs::exists(o / "trajectory_raw_gnss.tum"))
      opt_raw = rmse_at(georeg::io::read_tum((o / "trajectory_raw_gnss.tum").string()), *ds.truth_scans);
    std::string mode = "?";
    std::size_t rejected = 0, accepted_refined = 0;
    double seconds = 0.0, cpu = 0.0;
    if (fs::exists(o / "optimize_summary.json")) {
      const nlohmann::json j = nlohmann::json::parse(std::ifstream(o / "optimize_summary.json"));
      mode = j.value("trajectory_tum", "?");
      if (j.contains("raw_gnss")) rejected = j["raw_gnss"].value("gnss_rejected", std::size_t{0});
      accepted_refined = j["inputs"].value("refined_accepted", std::size_t{0});
      seconds = j.value("seconds", 0.0);
      cpu = j.value("cpu_seconds", 0.0);
    }
    if (mode == "refined" && fs::exists(o / "trajectory.tum"))
      opt_ref = rmse_at(georeg::io::read_tum((o / "trajectory.tum").string()), *ds.truth_scans);
    std::size_t outliers = 0;
    const fs::path gt = fs::path(data) / "truth" / "gnss_truth.csv";
    if (fs::exists(gt)) {
      georeg::io::CsvReader r(gt.string());
      const std::size_t c_out = r.column("is_outlier"), c_fix = r.column("has_fix");
      while (r.next()) outliers += (r.get_int(c_out, 0, 1) == 1 && r.get_int(c_fix, 0, 1) == 1) ? 1 : 0;
    }
    std::printf("| %s | %s | %s | %s | %zu of %zu fixes (%zu true outliers) | %zu | %.2f s wall, %.2f s CPU |\n",
                name.empty() ? data.c_str() : name.c_str(), fmt(raw_gnss).c_str(), fmt(opt_raw).c_str(),
                fmt(opt_ref).c_str(), rejected, gnss_world.size(), outliers, accepted_refined, seconds, cpu);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "georeg_optimize_eval: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
