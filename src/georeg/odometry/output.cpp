#include "georeg/odometry/output.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "georeg/common/error.h"
#include "georeg/io/csv.h"
#include "georeg/io/tum.h"

namespace georeg::odometry {
namespace {

std::vector<std::string> pose_columns(const std::string& prefix = "") {
  std::vector<std::string> c;
  for (const char* k : {"x", "y", "z", "qx", "qy", "qz", "qw"}) c.push_back(prefix + k);
  return c;
}

void add_pose(io::CsvWriter& w, const Eigen::Isometry3d& T) {
  const Eigen::Quaterniond q(T.linear());
  w.add(T.translation().x()).add(T.translation().y()).add(T.translation().z());
  w.add(q.x()).add(q.y()).add(q.z()).add(q.w());
}

std::vector<std::string> scan_columns() {
  std::vector<std::string> c{"index", "stamp", "keyframe", "keyframe_id", "has_T_o", "ref_keyframe_id",
                             "ref_scan_index", "ref_stamp"};
  for (const auto& s : pose_columns("T_o_")) c.push_back(s);
  for (const char* s : {"sigma_x", "sigma_y", "sigma_z", "sigma_rx", "sigma_ry", "sigma_rz"}) c.push_back(s);
  for (int i = 0; i < 6; ++i)
    for (int j = i; j < 6; ++j) c.push_back("cov_" + std::to_string(i) + std::to_string(j));
  for (const char* s : {"vx", "vy", "vz", "bgx", "bgy", "bgz", "points_raw", "points_non_finite", "points_cropped",
                        "points_registered", "iterations", "associations", "registered", "rejected",
                        "correction_m", "correction_deg", "ms"})
    c.push_back(s);
  return c;
}

}  // namespace

struct OdometryWriter::Impl {
  std::string dir;
  io::CsvWriter scans, keyframes, maps;
  sensors::Trajectory traj;
  bool closed = false;
  explicit Impl(const std::string& d)
      : dir(d),
        scans((std::filesystem::path(d) / "odometry_scans.csv").string(), scan_columns()),
        keyframes((std::filesystem::path(d) / "keyframes.csv").string(),
                  [] {
                    std::vector<std::string> c{"id", "scan_index", "stamp"};
                    for (const auto& s : pose_columns()) c.push_back(s);
                    return c;
                  }()),
        maps((std::filesystem::path(d) / "local_maps.csv").string(), [] {
          std::vector<std::string> c{"index", "t_ref", "t_begin", "t_end", "ref_scan_index", "scans",
                                     "scans_offered", "points", "ground_points", "surfels", "path_length_m"};
          for (const auto& s : pose_columns()) c.push_back(s);
          for (const char* s : {"center_x", "center_y", "center_z"}) c.push_back(s);
          return c;
        }()) {}
};

static std::string make_dir(const std::string& d) {
  std::error_code ec;
  std::filesystem::create_directories(d, ec);
  if (ec) throw InputError(d, "", "cannot create the output folder: " + ec.message());
  return d;
}

OdometryWriter::OdometryWriter(const std::string& out_dir) : impl_(std::make_unique<Impl>(make_dir(out_dir))) {}
OdometryWriter::~OdometryWriter() {
  try {
    close();
  } catch (...) {
  }
}

const sensors::Trajectory& OdometryWriter::trajectory() const { return impl_->traj; }
const std::string& OdometryWriter::dir() const { return impl_->dir; }

void OdometryWriter::write_scan(const ScanOdometry& o) {
  sensors::StampedPose p;
  p.t = o.stamp;
  p.p = o.T_odom_body.translation();
  p.q = Eigen::Quaterniond(o.T_odom_body.linear()).normalized();
  impl_->traj.push_back(p);

  auto& w = impl_->scans;
  w.add_int(static_cast<long long>(o.index)).add_time(o.stamp).add_int(o.keyframe ? 1 : 0);
  w.add_int(o.keyframe ? static_cast<long long>(o.keyframe_id) : -1).add_int(o.has_T_o ? 1 : 0);
  w.add_int(o.has_T_o ? static_cast<long long>(o.ref_keyframe_id) : -1);
  w.add_int(o.has_T_o ? static_cast<long long>(o.ref_scan_index) : -1).add_time(o.has_T_o ? o.ref_stamp : 0.0);
  add_pose(w, o.T_o);
  for (int i = 0; i < 6; ++i) w.add(std::sqrt(std::max(o.cov_T_o(i, i), 0.0)));
  for (int i = 0; i < 6; ++i)
    for (int j = i; j < 6; ++j) w.add(o.cov_T_o(i, j));
  w.add(o.v_odom.x()).add(o.v_odom.y()).add(o.v_odom.z());
  w.add(o.gyro_bias.x()).add(o.gyro_bias.y()).add(o.gyro_bias.z());
  for (std::size_t v : {o.points_raw, o.points_non_finite, o.points_cropped, o.points_registered})
    w.add_int(static_cast<long long>(v));
  w.add_int(o.iterations).add_int(static_cast<long long>(o.associations));
  w.add_int(o.registered ? 1 : 0).add_int(o.registration_rejected ? 1 : 0);
  w.add(o.correction_m).add(o.correction_deg).add(1e3 * o.seconds);
  w.end_row();

  if (o.keyframe) {
    auto& k = impl_->keyframes;
    k.add_int(static_cast<long long>(o.keyframe_id)).add_int(static_cast<long long>(o.index)).add_time(o.stamp);
    add_pose(k, o.T_odom_body);
    k.end_row();
  }
}

void OdometryWriter::write_local_map(const LocalMap& m) {
  auto& w = impl_->maps;
  std::size_t surfels = 0;
  for (std::size_t l = 0; l < m.surfels.num_levels(); ++l) surfels += m.surfels.surfels(l).size();
  w.add_int(static_cast<long long>(m.id)).add_time(m.t_ref).add_time(m.t_begin).add_time(m.t_end);
  w.add_int(static_cast<long long>(m.ref_scan_index)).add_int(static_cast<long long>(m.scans.size()));
  w.add_int(static_cast<long long>(m.scans_offered)).add_int(static_cast<long long>(m.num_points()));
  w.add_int(static_cast<long long>(m.ground_points_odom.size())).add_int(static_cast<long long>(surfels));
  w.add(m.path_length_m);
  add_pose(w, m.T_odom_body_ref);
  w.add(m.center_odom.x()).add(m.center_odom.y()).add(m.center_odom.z());
  w.end_row();
}

void OdometryWriter::close() {
  if (impl_->closed) return;
  impl_->closed = true;
  io::write_tum((std::filesystem::path(impl_->dir) / "odometry.tum").string(), impl_->traj);
  impl_->scans.close();
  impl_->keyframes.close();
  impl_->maps.close();
}

namespace {

nlohmann::json drift_json(const DriftResult& d) {
  nlohmann::json j;
  j["matched"] = d.matched;
  j["unmatched"] = d.unmatched;
  j["path_length_m"] = d.path_length_m;
  j["ate_rmse_m"] = d.ate_rmse_m;
  j["ate_max_m"] = d.ate_max_m;
  j["ate_rmse_pct"] = d.ate_rmse_pct;
  j["ate_max_pct"] = d.ate_max_pct;
  j["rpe_translation_pct"] = d.rpe_translation_pct;
  j["rpe_rotation_deg_per_m"] = d.rpe_rotation_deg_per_m;
  j["segments"] = d.segments;
  for (const auto& s : d.per_length)
    j["per_length"].push_back({{"length_m", s.length_m},
                               {"count", s.count},
                               {"translation_pct", s.translation_pct},
                               {"rotation_deg_per_m", s.rotation_deg_per_m}});
  return j;
}

std::string fmt(const char* f, double a) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, a);
  return buf;
}

}  // namespace

std::string summary_json(const RunSummary& r, const DriftResult* drift) {
  nlohmann::json j;
  j["mode"] = r.mode;
  j["scans"] = r.scans;
  j["processed"] = r.processed;
  j["skipped"] = {{"empty", r.skipped_empty}, {"outside_imu", r.skipped_outside_imu}, {"no_pose", r.skipped_no_pose}};
  j["points"] = {{"raw", r.points_raw},
                 {"non_finite", r.points_non_finite},
                 {"cropped", r.points_cropped},
                 {"time_outside_sweep", r.points_time_outside}};
  j["keyframes"] = r.keyframes;
  j["registration_rejected"] = r.registration_rejected;
  j["local_maps"] = r.local_maps;
  j["local_maps_dropped"] = r.local_maps_dropped;
  j["path_length_m"] = r.path_length_m;
  j["seconds"] = r.seconds;
  j["median_scan_ms"] = r.median_scan_ms;
  j["scans_per_second"] = r.scans_per_second;
  j["scans_per_second_median"] = r.median_scan_ms > 0.0 ? 1e3 / r.median_scan_ms : 0.0;
  if (drift) j["drift"] = drift_json(*drift);
  return j.dump(2) + "\n";
}

std::string summary_text(const RunSummary& r, const DriftResult* drift) {
  std::string s = "odometry (" + r.mode + "): " + std::to_string(r.processed) + " of " + std::to_string(r.scans) +
                  " scans, " + std::to_string(r.keyframes) + " keyframes, " + std::to_string(r.local_maps) +
                  " local maps, path " + fmt("%.1f", r.path_length_m) + " m\n";
  const std::size_t skipped = r.skipped_empty + r.skipped_outside_imu + r.skipped_no_pose;
  if (skipped > 0 || r.points_non_finite > 0 || r.registration_rejected > 0)
    s += "  skipped " + std::to_string(skipped) + " scans (" + std::to_string(r.skipped_empty) + " empty, " +
         std::to_string(r.skipped_outside_imu) + " outside the IMU span, " + std::to_string(r.skipped_no_pose) +
         " without external pose); " + std::to_string(r.points_non_finite) + " non-finite points dropped; " +
         std::to_string(r.registration_rejected) + " registrations rejected\n";
  s += "  time " + fmt("%.1f", r.seconds) + " s: " + fmt("%.1f", r.scans_per_second) + " scans/s overall, median " +
       fmt("%.1f", r.median_scan_ms) + " ms per scan (" +
       fmt("%.1f", r.median_scan_ms > 0.0 ? 1e3 / r.median_scan_ms : 0.0) + " scans/s)\n";
  if (drift) {
    s += "  drift vs truth (" + std::to_string(drift->matched) + " poses, " + fmt("%.1f", drift->path_length_m) +
         " m): ATE after rigid alignment RMSE " + fmt("%.3f", drift->ate_rmse_m) + " m = " +
         fmt("%.3f", drift->ate_rmse_pct) + " %, max " + fmt("%.3f", drift->ate_max_m) + " m = " +
         fmt("%.3f", drift->ate_max_pct) + " %\n";
    s += "  relative error over segments: " + fmt("%.3f", drift->rpe_translation_pct) + " % translation, " +
         fmt("%.5f", drift->rpe_rotation_deg_per_m) + " deg/m rotation (" + std::to_string(drift->segments) +
         " segments)\n";
    s += "    length [m]  segments  trans [%]  rot [deg/m]\n";
    for (const auto& l : drift->per_length) {
      char line[128];
      std::snprintf(line, sizeof line, "    %10.0f  %8zu  %9.3f  %11.5f\n", l.length_m, l.count, l.translation_pct,
                    l.rotation_deg_per_m);
      s += line;
    }
  }
  return s;
}

}  // namespace georeg::odometry
