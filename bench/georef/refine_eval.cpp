// Figures of `georeg refine` against the simulated truth (issue 6, DESIGN.md §6):
// accepted refined poses vs truth/trajectory.tum at their reference stamps.
//
//   georeg_refine_eval --data DATASET_DIR --refined OUT/refined_gnss.csv [--name campus] [--false-accept-m 0.5]
//   georeg_refine_eval --data DATASET_DIR --model MODEL_DIR --out OUT [--set key=value ...] ...
// The second form first runs the refine stage exactly as `georeg refine`
// (georef::run_refine, reusing OUT/odometry.tum when present) and evaluates
// OUT/refined_gnss.csv; --set overrides settings as in `georeg refine --set`.
//
// Prints one Markdown table row:
//   | name | local maps | accepted (%) | accepted RMSE 3D / 2D [m] | false accepts (> 0.5 m) |
//   | rejected within 0.5 m | median search [ms] |
// With --sweep: the same figures for other acceptance thresholds gamma / tau,
// recomputed from the rows (refine writes the best converged pose, s_W and both
// kappa also for rejected rows), i.e. without re-running the search.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "georeg/common/error.h"
#include "georeg/georef/refine_run.h"
#include "georeg/io/config.h"
#include "georeg/model/model_cache.h"
#include "georeg/io/dataset.h"
#include "georeg/io/refined_gnss.h"
#include "georeg/odometry/external_odometry.h"
#include "georeg/odometry/run_odometry.h"

using namespace georeg;

int main(int argc, char** argv) {
  std::string data, refined, name = "-", model_dir, out_dir;
  std::vector<std::string> overrides;
  double false_accept_m = 0.5;
  bool sweep = false;
  for (int i = 1; i < argc; i += 2) {
    const std::string k = argv[i];
    if (k == "--sweep") {
      sweep = true;
      --i;
      continue;
    }
    if (i + 1 >= argc) {
      std::fprintf(stderr, "option %s needs a value\n", k.c_str());
      return 2;
    }
    if (k == "--data") data = argv[i + 1];
    else if (k == "--refined") refined = argv[i + 1];
    else if (k == "--name") name = argv[i + 1];
    else if (k == "--model") model_dir = argv[i + 1];
    else if (k == "--out") out_dir = argv[i + 1];
    else if (k == "--set") overrides.push_back(argv[i + 1]);
    else if (k == "--false-accept-m") false_accept_m = std::stod(argv[i + 1]);
    else {
      std::fprintf(stderr, "unknown option %s\n", k.c_str());
      return 2;
    }
  }
  if (!out_dir.empty() && refined.empty()) refined = out_dir + "/refined_gnss.csv";
  if (data.empty() || refined.empty()) {
    std::fprintf(stderr, "usage: %s --data DATASET_DIR --refined refined_gnss.csv [--name NAME]\n", argv[0]);
    return 2;
  }
  try {
    const io::Dataset ds = io::open_dataset(data);
    if (!ds.truth_trajectory) throw InputError(data, "", "expected truth/trajectory.tum (a simulated dataset)");
    if (!model_dir.empty()) {
      if (out_dir.empty()) throw InputError("arguments", "--out", "--model needs --out");
      georef::RefineRunConfig cfg;
      io::apply_config_overrides(cfg, overrides);
      const model::BuiltModel model = model::load_model_cache(model::model_cache_path(model_dir));
      georef::RefineRunOptions opt;
      opt.quiet = true;
      const auto sum = georef::run_refine(ds, model, cfg, out_dir, opt);
      std::fprintf(stderr, "%s", georef::refine_summary_text(sum).c_str());
    }
    const auto rows = io::read_refined_gnss(refined);
    std::size_t accepted = 0, false_accepts = 0, rejected_good = 0, no_truth = 0;
    double se3 = 0.0, se2 = 0.0, worst = 0.0;
    std::vector<double> ms;
    for (const auto& r : rows) {
      if (r.n_hypotheses > 0) ms.push_back(r.search_ms);
      const auto T = odometry::interpolate_pose(*ds.truth_trajectory, r.t, 0.1);
      if (!T) {
        ++no_truth;
        continue;
      }
      const Eigen::Vector3d e = r.p_world - T->translation();
      if (!r.accepted) {
        if (e.allFinite() && e.norm() <= false_accept_m) ++rejected_good;
        continue;
      }
      ++accepted;
      se3 += e.squaredNorm();
      se2 += e.head<2>().squaredNorm();
      worst = std::max(worst, e.norm());
      if (e.norm() > false_accept_m) {
        ++false_accepts;
        std::fprintf(stderr, "false accept at t = %.3f: %.2f m off (s_W %.3f, kappa %.1f / %.1f)\n", r.t, e.norm(),
                     r.score, r.kappa_local, r.kappa_model);
      }
    }
    const double n = double(std::max<std::size_t>(accepted, 1));
    std::printf("| name | local maps | accepted | accepted RMSE 3D / 2D [m] | worst [m] | false accepts (> %.1f m) | "
                "rejected within %.1f m | median search [ms] |\n|---|---|---|---|---|---|---|---|\n",
                false_accept_m, false_accept_m);
    std::printf("| %s | %zu | %zu (%.1f %%) | %.3f / %.3f | %.3f | %zu | %zu | %.0f |\n", name.c_str(), rows.size(),
                accepted, rows.empty() ? 0.0 : 100.0 * double(accepted) / double(rows.size()), std::sqrt(se3 / n),
                std::sqrt(se2 / n), worst, false_accepts, rejected_good, odometry::median(ms));
    if (no_truth) std::printf("(%zu rows outside the truth trajectory)\n", no_truth);
    if (sweep) {
      std::printf("\n| gamma | tau | accepted | RMSE 3D [m] | false accepts |\n|---|---|---|---|---|\n");
      for (double gamma : {0.6, 0.7, 0.75, 0.8, 0.85, 0.9}) {
        for (double tau : {20.0, 50.0, 100.0, 200.0, 1000.0}) {
          std::size_t acc = 0, fa = 0;
          double se = 0.0;
          for (const auto& r : rows) {
            if (r.n_hypotheses == 0 || !r.p_world.allFinite()) continue;
            if (!(r.score > gamma && r.kappa_local < tau && r.kappa_model < tau)) continue;
            const auto T = odometry::interpolate_pose(*ds.truth_trajectory, r.t, 0.1);
            if (!T) continue;
            const double e = (r.p_world - T->translation()).norm();
            ++acc;
            se += e * e;
            fa += e > false_accept_m ? 1 : 0;
          }
          std::printf("| %.2f | %.0f | %zu (%.1f %%) | %.3f | %zu |\n", gamma, tau, acc,
                      rows.empty() ? 0.0 : 100.0 * double(acc) / double(rows.size()),
                      acc ? std::sqrt(se / double(acc)) : 0.0, fa);
        }
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
