// georeg_filter_eval: precision / recall of the geometric filter (labels
// ignored) against the labels of simulated dataset folders, and its time per
// scan. Reproduces the issue-5 figure:
//
//   georeg_filter_eval [--every N] [--repeat R] [--threads T] [--config filter.yaml] [--no-attitude] DIR...
//
// --every N evaluates every N-th scan; --repeat R times each scan R times and
// keeps the median (the figure printed is the median over scans of those).
//
// Each DIR is a dataset folder (georeg simulate). Labels in the PLYs are the
// reference: simulate with `--set lidar.label_confusion_rate=0` for exact
// truth (with confusion the figure is measured against noisy labels). The up
// direction of every scan comes from attitude.csv (roll/pitch of the AHRS,
// nearest sample to the scan's mid time) unless --no-attitude (then +z of the
// lidar frame). Output: one block per folder and a final line per folder
// "RESULT <dir> precision P recall R ms_median M".
#include <tbb/global_control.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cstdio>
#include <ctime>
#include <cstdlib>
#include <exception>
#include <memory>
#include <string>
#include <vector>

#include "georeg/common/log.h"
#include "georeg/filter/evaluation.h"
#include "georeg/filter/semantic_filter.h"
#include "georeg/io/config.h"
#include "georeg/io/dataset.h"

namespace {

using namespace georeg;

int usage() {
  std::fprintf(stderr,
               "usage: georeg_filter_eval [--every N] [--repeat R] [--threads T] [--config filter.yaml] [--no-attitude] DIR...\n");
  return 2;
}

Eigen::Vector3f up_in_lidar(const io::Dataset& ds, double t) {
  const auto& att = ds.attitude;
  const Eigen::Quaterniond q_body_lidar = ds.info.lidar.T_body_lidar.rotation;
  Eigen::Quaterniond q_enu_body = Eigen::Quaterniond::Identity();
  if (!att.empty()) {
    auto it = std::lower_bound(att.begin(), att.end(), t,
                               [](const sensors::AttitudeSample& a, double s) { return a.t < s; });
    if (it == att.end()) --it;
    if (it != att.begin() && std::abs(std::prev(it)->t - t) < std::abs(it->t - t)) --it;
    q_enu_body = it->q_enu_body;
  }
  return ((q_enu_body * q_body_lidar).conjugate() * Eigen::Vector3d::UnitZ()).cast<float>();
}

/// CPU time of the whole process (all threads) [ms]: the cost of a call on a
/// loaded machine, where wall time mostly measures the other processes.
double cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  std::size_t every = 1, repeat = 1;
  int threads = 0;
  bool use_attitude = true;
  std::string config_path;
  std::vector<std::string> dirs;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--every" && i + 1 < argc) every = std::max<std::size_t>(1, std::strtoul(argv[++i], nullptr, 10));
    else if (a == "--repeat" && i + 1 < argc) repeat = std::max<std::size_t>(1, std::strtoul(argv[++i], nullptr, 10));
    else if (a == "--threads" && i + 1 < argc) threads = std::atoi(argv[++i]);
    else if (a == "--config" && i + 1 < argc) config_path = argv[++i];
    else if (a == "--no-attitude") use_attitude = false;
    else if (!a.empty() && a[0] == '-') return usage();
    else dirs.push_back(a);
  }
  if (dirs.empty()) return usage();
  std::unique_ptr<tbb::global_control> limit;
  if (threads > 0)
    limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                  static_cast<std::size_t>(threads));
  try {
    filter::FilterConfig config;
    if (!config_path.empty()) io::load_config_file(config_path, config);
    config.mode = filter::FilterMode::kGeometric;  // labels ignored: they are the reference
    std::vector<std::string> results;
    for (const std::string& dir : dirs) {
      const io::Dataset ds = io::open_dataset(dir);
      filter::KeepScore total;
      std::vector<double> ms, cpu;
      std::size_t points = 0, non_finite = 0, voxels = 0, planar = 0, segments = 0, building_segments = 0;
      Progress progress("filter " + dir, ds.num_scans());
      for (std::size_t i = 0; i < ds.num_scans(); i += every) {
        const sensors::Scan scan = ds.load_scan(i);
        if (!scan.cloud.has_label())
          throw InputError(ds.scan_path(i), InputError::field("label"), "the evaluation needs reference labels");
        const double t_mid = scan.stamp + 0.5 / ds.info.lidar.rate_hz;
        const Eigen::Vector3f up = use_attitude ? up_in_lidar(ds, t_mid) : Eigen::Vector3f::UnitZ();
        filter::FilterStats st;
        std::vector<std::uint8_t> mask;
        std::vector<double> runs, cpu_runs;
        for (std::size_t r = 0; r < repeat; ++r) {
          const double cpu0 = cpu_ms();
          const Stopwatch sw;
          mask = filter::keep_mask(scan.cloud, up, config, &st);
          runs.push_back(sw.milliseconds());
          cpu_runs.push_back(cpu_ms() - cpu0);
        }
        ms.push_back(median(runs));
        cpu.push_back(median(cpu_runs));
        total += filter::score_keep_mask(mask, scan.cloud.label, config);
        points += scan.cloud.size();
        non_finite += st.non_finite;
        voxels += st.voxels;
        planar += st.planar_voxels;
        segments += st.segments;
        building_segments += st.building_segments;
        progress.update(i + 1);
      }
      progress.finish();
      std::printf("%s: %zu scans, %zu points (%zu non-finite)\n", dir.c_str(), ms.size(), points, non_finite);
      const double ns = static_cast<double>(std::max<std::size_t>(1, ms.size()));
      std::printf("  per scan: %.0f voxels (%.0f planar), %.0f segments (%.0f building)\n",
                  static_cast<double>(voxels) / ns, static_cast<double>(planar) / ns, static_cast<double>(segments) / ns,
                  static_cast<double>(building_segments) / ns);
      std::printf("  precision %.4f  recall %.4f  (TP %zu FP %zu FN %zu TN %zu)\n", total.precision(), total.recall(),
                  total.true_positive, total.false_positive, total.false_negative, total.true_negative);
      for (int l = 1; l < sensors::kNumLabels; ++l) {
        const auto k = static_cast<std::size_t>(l);
        if (total.total[k] == 0) continue;
        std::printf("  %-10s %10zu points, kept %6.2f %%\n", sensors::label_name(static_cast<sensors::Label>(l)),
                    total.total[k], 100.0 * static_cast<double>(total.kept[k]) / static_cast<double>(total.total[k]));
      }
      const auto [mn, mx] = std::minmax_element(ms.begin(), ms.end());
      std::printf("  time per scan: median %.2f ms wall (min %.2f, max %.2f), median %.2f ms CPU (all threads)\n",
                  median(ms), *mn, *mx, median(cpu));
      char line[512];
      std::snprintf(line, sizeof line, "RESULT %s precision %.4f recall %.4f ms_median %.2f cpu_ms_median %.2f",
                    dir.c_str(), total.precision(), total.recall(), median(ms), median(cpu));
      results.emplace_back(line);
    }
    for (const auto& r : results) std::printf("%s\n", r.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "georeg_filter_eval: %s\n", e.what());
    return 1;
  }
  return 0;
}
