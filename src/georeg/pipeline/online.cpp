#include "georeg/pipeline/online.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <future>
#include <ostream>

#include "georeg/common/log.h"
#include "georeg/georef/initial_pose.h"
#include "georeg/georef/refine_run.h"
#include "georeg/odometry/run_odometry.h"

namespace georeg::pipeline {
namespace {

using Clock = std::chrono::steady_clock;

double ms_between(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

struct PendingSearch {
  Clock::time_point closed;
  std::future<georef::LocalMapRefinement> result;
};

}  // namespace

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const auto k = static_cast<std::size_t>(std::ceil(q * double(v.size())));
  return v[std::min(v.size() - 1, k == 0 ? 0 : k - 1)];
}

OnlineResult run_online(const io::Dataset& ds, const model::BuiltModel& model, const RunConfig& config,
                        std::ostream& out, const OnlineOptions& opt) {
  Stopwatch total;
  RunConfig cfg = config;
  // Local maps must share the model's surfel levels to be registered against it.
  cfg.stages.odometry.local_maps.surfels.cell_sizes_m = model.surfels.config().cell_sizes_m;
  const georef::RefineSetup setup = georef::make_refine_setup(ds, model, cfg.stages.refine);
  georef::RefineInputs inputs = setup.inputs;
  const georef::RefineConfig& rcfg = cfg.stages.refine;

  OnlineResult res;
  std::optional<Eigen::Isometry3d> refined_anchor;
  std::deque<PendingSearch> pending;
  auto collect = [&](bool wait) {
    while (!pending.empty()) {
      auto& p = pending.front();
      if (!wait && p.result.wait_for(std::chrono::seconds(0)) != std::future_status::ready) break;
      georef::LocalMapRefinement r = p.result.get();
      res.search_delay_ms.push_back(ms_between(p.closed, Clock::now()));
      ++res.local_maps;
      if (r.row.accepted) {
        ++res.accepted;
        refined_anchor = r.T_map_odom;
        inputs.tracked_yaw_map_odom = georef::yaw_of(r.T_map_odom.linear());  // RefineConfig::track_yaw
        inputs.tracked_map_odom = std::pair{r.row.t, r.T_map_odom};           // RefineConfig::track_position
      }
      pending.pop_front();
    }
  };

  out << "scan,t,x,y,z,qx,qy,qz,qw,anchor,latency_ms\n";
  const Eigen::Matrix3d R_map_enu = georef::rot_z(inputs.meridian_convergence_rad);
  Clock::time_point scan_start = Clock::now();
  odometry::RunOptions ro;
  ro.quiet = opt.quiet;
  ro.max_scans = opt.max_scans;
  odometry::RunCallbacks cb;
  cb.on_scan = [&](const odometry::ScanOdometry& o) {
    collect(false);
    Eigen::Isometry3d T_map_odom;
    const char* source = "refined";
    if (refined_anchor) {
      T_map_odom = *refined_anchor;
    } else {
      std::string why;
      const auto p = georef::interpolate_fix(inputs.fixes, o.stamp, rcfg.initial_pose, &why);
      const auto q = georef::interpolate_attitude(inputs.attitude, o.stamp, rcfg.max_attitude_gap_s);
      if (!p || !q) {
        ++res.without_anchor;
        scan_start = Clock::now();
        return;
      }
      // Gravity-aligned odom frame: only the yaw of R_map_odom ([P] III-C).
      const Eigen::Matrix3d R_map_body = R_map_enu * q->toRotationMatrix();
      T_map_odom = Eigen::Isometry3d::Identity();
      T_map_odom.linear() = georef::rot_z(georef::yaw_of(R_map_body * o.T_odom_body.linear().transpose()));
      T_map_odom.translation() = *p - T_map_odom.linear() * o.T_odom_body.translation();
      source = "gnss";
    }
    const Eigen::Isometry3d T = T_map_odom * o.T_odom_body;
    const Eigen::Vector3d pw = T.translation() + inputs.origin;
    const Eigen::Quaterniond qw(T.linear());
    char line[320];
    std::snprintf(line, sizeof line, "%zu,%.6f,%.4f,%.4f,%.4f,%.9f,%.9f,%.9f,%.9f,%s,", o.index, o.stamp, pw.x(),
                  pw.y(), pw.z(), qw.x(), qw.y(), qw.z(), qw.w(), source);
    out << line;
    const double latency = ms_between(scan_start, Clock::now());
    std::snprintf(line, sizeof line, "%.3f\n", latency);
    out << line;
    out.flush();
    res.latency_ms.push_back(latency);
    ++res.poses;
    ++(refined_anchor ? res.from_refined : res.from_gnss);
    scan_start = Clock::now();  // the next scan is read (prefetched) from here on
  };
  cb.on_local_map = [&](odometry::LocalMap&& m) {
    // The grid search on a worker thread; the odometry goes on meanwhile.
    auto map = std::make_shared<odometry::LocalMap>(std::move(m));
    const georef::RefineInputs in = inputs;  // the yaw tracked so far
    pending.push_back({Clock::now(), std::async(std::launch::async, [map, in, rcfg] {
                         return georef::refine_local_map(*map, in, rcfg);
                       })});
  };
  odometry::run_odometry(ds, cfg.stages.odometry, ro, cb);
  collect(true);
  res.median_latency_ms = quantile(res.latency_ms, 0.5);
  res.p95_latency_ms = quantile(res.latency_ms, 0.95);
  res.median_search_delay_ms = quantile(res.search_delay_ms, 0.5);
  res.seconds = total.seconds();
  return res;
}

}  // namespace georeg::pipeline
