#include "georeg/sim/simulator.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <future>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "georeg/common/error.h"
#include "georeg/common/log.h"
#include "georeg/geo/converter.h"
#include "georeg/io/config.h"
#include "georeg/sim/city_files.h"
#include "georeg/sim/gauss_markov.h"
#include "georeg/sim/raycaster.h"
#include "georeg/sim/route_focus.h"

namespace georeg::sim {

namespace fs = std::filesystem;

OusterBeams scenario_beams(const ScenarioConfig& s) {
  if (!s.lidar_metadata.empty()) return load_ouster_metadata(s.lidar_metadata);
  OusterBeams b;
  const int rings = 128;
  for (int i = 0; i < rings; ++i) {
    b.altitude_deg.push_back(45.0 - 90.0 * i / (rings - 1));
    b.azimuth_deg.push_back(0.0);
  }
  // Ouster OS-0 values (sensor metadata "lidar_origin_to_beam_origin_mm" and
  // "lidar_to_sensor_transform": 180° about z, 36.18 mm up).
  b.lidar_origin_to_beam_origin_mm = 27.67;
  b.lidar_to_sensor = Eigen::Isometry3d::Identity();
  b.lidar_to_sensor.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  b.lidar_to_sensor.translation() = Eigen::Vector3d(0.0, 0.0, 0.03618);
  b.columns = 1024;
  b.rate_hz = 10.0;
  b.product = "OS-0-128 (uniform beam model)";
  b.source = "built-in";
  return b;
}

namespace {

std::uint64_t folder_bytes(const std::string& dir) {
  std::uint64_t n = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) n += e.file_size();
  return n;
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("cannot write " + path);
  f << text;
  if (!f) throw std::runtime_error("error writing " + path);
}

/// A CSV written with fixed formats (deterministic bytes).
class TruthCsv {
 public:
  TruthCsv(const std::string& path, const char* header) : f_(std::fopen(path.c_str(), "wb")), path_(path) {
    if (!f_) throw std::runtime_error("cannot write " + path);
    std::fprintf(f_, "%s\n", header);
  }
  ~TruthCsv() {
    if (f_) std::fclose(f_);
  }
  TruthCsv(const TruthCsv&) = delete;
  TruthCsv& operator=(const TruthCsv&) = delete;
  std::FILE* get() { return f_; }

 private:
  std::FILE* f_;
  std::string path_;
};

sensors::Trajectory to_world(sensors::Trajectory traj, const Eigen::Vector3d& origin) {
  for (auto& p : traj) p.p += origin;
  return traj;
}

City make_city(const ScenarioConfig& s) {
  if (s.city_source == CitySource::kFiles) return city_from_model(s.city_files, s.dem_files, s.model_city);
  return generate_city(s.city, stream_seed(s.seed, "city"));
}


io::DatasetInfo dataset_info(const ScenarioConfig& s, const City& city, const OusterBeams& beams) {
  io::DatasetInfo info;
  info.crs = city.crs;
  info.origin = city.origin;
  info.description = "georeg simulate: scenario '" + s.name + "' seed " + std::to_string(s.seed) + ". " +
                     s.description +
                     ". attitude.csv is body -> ENU (true north); the map frame is grid north (meridian "
                     "convergence applies). GNSS heights are ellipsoidal.";
  info.lidar.model = beams.product.empty() ? "OS-0-128" : beams.product;
  info.lidar.rings = beams.rings();
  info.lidar.columns = s.lidar.columns > 0 ? s.lidar.columns : beams.columns;
  info.lidar.rate_hz = s.lidar.rate_hz > 0.0 ? s.lidar.rate_hz : beams.rate_hz;
  info.lidar.max_range_m = s.lidar.max_range_m;
  info.lidar.T_body_lidar = s.T_body_lidar;
  info.imu.rate_hz = s.imu.rate_hz;
  info.imu.gyro_noise_density = s.imu.gyro_noise_density;
  info.imu.accel_noise_density = s.imu.accel_noise_density;
  info.imu.gyro_random_walk = s.imu.gyro_bias_random_walk;
  info.imu.accel_random_walk = s.imu.accel_bias_random_walk;
  info.gnss.rate_hz = s.gnss.rate_hz;
  info.gnss.lever_arm_m = s.gnss.lever_arm_m;
  info.attitude.rate_hz = s.attitude.rate_hz;
  info.attitude.has_magnetometer = s.attitude.has_magnetometer;
  return info;
}

}  // namespace

FlightEnvironment flight_environment(const ScenarioConfig& s, const City& city, const RayCaster& caster) {
  FlightEnvironment env;
  const Eigen::Vector2d o = city.origin.head<2>();
  env.bounds = Eigen::AlignedBox2d(city.bounds.min() - o, city.bounds.max() - o);
  env.ground_z = [&caster](double x, double y) { return caster.ground_height(x, y); };
  env.top_z = [&caster](double x, double y) { return caster.surface_height(x, y); };
  env.clearance = [&caster](const Eigen::Vector3d& p, double r) { return caster.clearance(p, r); };
  env.obstacle_mesh = &caster.world().mesh;
  if (s.visit_canyon_streets)
    for (const Street& st : city.streets)
      if (st.canyon)
        for (double f : {0.3, 0.7}) env.visit_points.push_back((1.0 - f) * st.a + f * st.b - o);
  if (city.synthetic) return env;
  for (const BuildingInfo& b : city.buildings) {
    if (b.footprint.empty() || b.footprint[0].size() < 3) continue;
    std::vector<Eigen::Vector2d> ring;
    ring.reserve(b.footprint[0].size());
    for (const Eigen::Vector2d& p : b.footprint[0]) ring.push_back(p - o);
    env.building_footprints.push_back(std::move(ring));
  }

  // Tiles read from files: a loop around the most built-up part, or for a
  // canyon flight around the tiles' most sky-blocked street point, passing
  // the most blocked ones near it.
  const RouteFocusConfig& rf = s.model_city.route;
  const Eigen::AlignedBox2d area = densest_building_area(city, rf.area_m, rf.density_step_m);
  env.loop_area = Eigen::AlignedBox2d(area.min() - o, area.max() - o);
  if (s.visit_canyon_streets && s.flight.route == RouteMode::kAuto && rf.canyon_points > 0) {
    const double clearance = s.flight.limits.min_clearance_m + s.flight.clearance_margin_m;
    const auto find = [&](const Eigen::AlignedBox2d& where, int count) {
      RouteFocusConfig one = rf;
      one.canyon_points = count;
      return canyon_points(caster, where, s.flight.height_agl_m, clearance, one, s.gnss.sky_elevation_mask_deg,
                           s.gnss.sky_rays, s.gnss.multipath_onset_fraction, env.building_footprints,
                           s.flight.max_building_distance_m);
    };
    const auto deepest = find(env.bounds, 1);
    if (deepest.empty()) {
      spdlog::warn("simulate: visit_canyon_streets: no street point of the tiles has more than {:.0f} % of its "
                   "sky blocked at {:.1f} m above ground; the flight has no canyon",
                   100.0 * s.gnss.multipath_onset_fraction, s.flight.height_agl_m);
    } else {
      // The loop square around the deepest point, kept inside the bounds.
      const Eigen::Vector2d half = 0.5 * env.bounds.sizes().cwiseMin(Eigen::Vector2d::Constant(rf.area_m));
      const Eigen::Vector2d c =
          deepest.front().xy_map.cwiseMax(env.bounds.min() + half).cwiseMin(env.bounds.max() - half);
      env.loop_area = Eigen::AlignedBox2d(c - half, c + half);
      env.start_at_visit_points = true;
      for (const CanyonPoint& p : find(env.loop_area, rf.canyon_points)) {
        env.visit_points.push_back(p.xy_map);
        spdlog::info("simulate: canyon point (map {:.0f}, {:.0f}): {:.0f} % of the sky blocked at {:.1f} m above "
                     "ground", p.xy_map.x(), p.xy_map.y(), 100.0 * p.blocked_fraction, s.flight.height_agl_m);
      }
    }
  }
  spdlog::info("simulate: auto route laid in {:.0f} x {:.0f} m around map ({:.0f}, {:.0f}){}",
               env.loop_area.sizes().x(), env.loop_area.sizes().y(), env.loop_area.center().x(),
               env.loop_area.center().y(), env.visit_points.empty() ? " (densest buildings)" : " (deepest canyon)");
  return env;
}

SimulationSummary simulate(const ScenarioConfig& s, const SimulateOptions& opt) {
  const std::string source = "scenario " + s.name;
  check_scenario(s, source);
  if (opt.out_dir.empty()) throw std::invalid_argument("simulate: no output folder");
  Stopwatch total;
  SimulationSummary sum;
  sum.scenario = s.name;
  sum.seed = s.seed;

  // City (the model) and the true world.
  Stopwatch sw;
  const City city = make_city(s);
  sum.seconds_city = sw.seconds();
  sum.crs = city.crs;
  sum.city = s.city_source == CitySource::kFiles ? "files" : "synthetic";
  spdlog::info("simulate: city: {} buildings, {} LoD2 polygons ({:.1f} s)", city.buildings.size(), city.lod2.size(),
               sum.seconds_city);
  sw.reset();
  const World world = build_world(city, s.world, stream_seed(s.seed, "world"));
  RayCaster caster(world);
  for (std::size_t i = 0; i < world.stats.removed_building_ids.size(); ++i)
    sum.removed_buildings.emplace_back(world.stats.removed_building_ids[i], world.stats.removed_building_centres[i]);
  for (std::size_t i = 0; i < world.stats.added_building_ids.size(); ++i)
    sum.added_buildings.emplace_back(world.stats.added_building_ids[i], world.stats.added_building_centres[i]);
  sum.seconds_world = sw.seconds();
  spdlog::info("simulate: true world: {} triangles, {} moving objects ({:.1f} s)", world.mesh.size(),
               world.movers.size(), sum.seconds_world);

  // True trajectory.
  sw.reset();
  const FlightEnvironment env = flight_environment(s, city, caster);
  const GeneratedTrajectory flight = generate_trajectory(s.flight, env, stream_seed(s.seed, "flight"), source);
  const TrueTrajectory& truth = flight.truth;
  sum.seconds_trajectory = sw.seconds();
  sum.trajectory = flight.check;
  sum.flight_s = truth.duration();
  sum.path_length_m = flight.check.path_length_m;
  spdlog::info("simulate: flight {:.0f} s, {:.0f} m, {} laps; max speed {:.2f} m/s, min clearance {:.2f} m ({:.1f} s)",
               sum.flight_s, sum.path_length_m, flight.route.laps, flight.check.max_speed_mps,
               flight.check.min_clearance_m, sum.seconds_trajectory);

  const OusterBeams beams = scenario_beams(s);
  fs::create_directories(opt.out_dir);
  io::DatasetWriter writer(opt.out_dir, dataset_info(s, city, beams));
  fs::create_directories(fs::path(opt.out_dir) / "truth");
  write_text((fs::path(opt.out_dir) / "truth" / "scenario.yaml").string(), scenario_yaml(s));

  // Model files exactly as the city was given (georeg model build runs on them).
  sw.reset();
  CityFilesConfig files;
  files.citygml = s.truth_model.citygml;
  files.dem = s.truth_model.dem;
  files.als = s.truth_model.als;
  files.als_config = s.truth_model.als_config;
  files.citygml_options.write_solid = s.truth_model.citygml_solid;
  write_city_files(city, writer.truth_model_dir(), &caster, files, stream_seed(s.seed, "model_files"));
  sum.seconds_model_files = sw.seconds();

  // LiDAR scans: column-wise poses along the truth; writing overlaps the next scan.
  sw.reset();
  const double t0 = truth.t_begin(), t1 = truth.t_end();
  sensors::Trajectory scan_truth;
  if (s.write_scans) {
    const double rate = s.lidar.rate_hz > 0.0 ? s.lidar.rate_hz : beams.rate_hz;
    const auto n_scans = static_cast<std::size_t>(std::floor((t1 - t0) * rate + 1e-9));
    const Eigen::Isometry3d T_body_lidar = s.T_body_lidar.isometry();
    const PoseFunction pose_fn = [&](double t) { return truth.pose(t) * T_body_lidar; };
    Progress progress("simulate: scans", n_scans, opt.quiet);
    std::future<void> pending;
    ScanStats stats;
    for (std::size_t i = 0; i < n_scans; ++i) {
      const double stamp = t0 + static_cast<double>(i) / rate;
      caster.set_time(stamp + 0.5 / rate);
      auto scan = std::make_shared<sensors::Scan>();
      scan->index = i;
      scan->stamp = stamp;
      ScanStats st;
      scan->cloud = simulate_scan(caster, beams, s.lidar, stamp, pose_fn, stream_seed(s.seed, "lidar") + i, &st);
      stats.add(st);
      sum.points += scan->cloud.size();
      const Eigen::Isometry3d T = truth.pose(stamp);
      scan_truth.push_back({stamp, T.translation() + city.origin, Eigen::Quaterniond(T.linear())});
      if (pending.valid()) pending.get();
      pending = std::async(std::launch::async, [&writer, scan] { writer.append_scan(*scan); });
      progress.update(i + 1);
    }
    if (pending.valid()) pending.get();
    progress.finish();
    sum.scans = n_scans;
    writer.write_truth_scans(scan_truth);
  }
  sum.seconds_scans = sw.seconds();

  // IMU, attitude, GNSS.
  sw.reset();
  const ImuSimulation imu = simulate_imu(truth, t0, t1, s.imu, s.seed);
  writer.write_imu(imu.samples);
  sum.imu_samples = imu.samples.size();
  sum.imu_saturated = imu.saturated;
  {
    TruthCsv f((fs::path(opt.out_dir) / "truth" / "imu_bias.csv").string(), "t,bgx,bgy,bgz,bax,bay,baz");
    for (const auto& b : imu.bias)
      std::fprintf(f.get(), "%.6f,%.9e,%.9e,%.9e,%.9e,%.9e,%.9e\n", b.t, b.gyro.x(), b.gyro.y(), b.gyro.z(),
                   b.accel.x(), b.accel.y(), b.accel.z());
  }

  const geo::GeoConverter geo(city.crs, s.geo);
  const Eigen::Vector3d centre_world = city.origin + truth.state(t0).p_map;
  const geo::Geodetic centre = geo.to_geodetic(centre_world);
  const double gamma = geo.meridian_convergence(centre.lat_deg, centre.lon_deg);
  const AttitudeSimulation att = simulate_attitude(truth, t0, t1, s.attitude, gamma, s.seed);
  writer.write_attitude(att.samples);
  sum.attitude_samples = att.samples.size();
  {
    TruthCsv f((fs::path(opt.out_dir) / "truth" / "attitude_error.csv").string(),
               "t,roll_err_rad,pitch_err_rad,yaw_err_rad,meridian_convergence_rad");
    for (std::size_t k = 0; k < att.samples.size(); ++k)
      std::fprintf(f.get(), "%.6f,%.9e,%.9e,%.9e,%.9e\n", att.samples[k].t, att.error_rpy_rad[k].x(),
                   att.error_rpy_rad[k].y(), att.error_rpy_rad[k].z(), gamma);
  }

  const SkyQuery sky = [&](const Eigen::Vector3d& p) {
    const RayCaster::SkyView v = caster.sky_view(p, s.gnss.sky_elevation_mask_deg, s.gnss.sky_rays);
    SkyView out;
    out.blocked_fraction = v.blocked_fraction;
    out.blocked_direction = v.blocked_direction.head<2>();
    return out;
  };
  const std::vector<GnssEpoch> epochs = simulate_gnss(truth, t0, t1, s.gnss, sky, s.seed);
  sum.gnss_epochs = epochs.size();
  std::vector<sensors::GnssFix> fixes;
  fixes.reserve(epochs.size());
  double se_h = 0.0, se_3d = 0.0, se_in = 0.0, sum_open = 0.0, sum_blocked = 0.0, sum_sky = 0.0;
  std::size_t inliers = 0;
  const double blocked_from = 0.5 * (s.gnss.multipath_onset_fraction + s.gnss.multipath_full_fraction);
  {
    TruthCsv f((fs::path(opt.out_dir) / "truth" / "gnss_truth.csv").string(),
               "t,x_true,y_true,z_true,x_meas,y_meas,z_meas,bias_x,bias_y,bias_z,multipath_x,multipath_y,"
               "multipath_z,noise_x,noise_y,noise_z,outlier_x,outlier_y,outlier_z,sky_blocked_fraction,is_outlier,"
               "has_fix,reported_sigma_h,reported_sigma_v");
    for (const GnssEpoch& e : epochs) {
      const Eigen::Vector3d wt = e.antenna_map + city.origin, wm = e.measured_map() + city.origin;
      const Eigen::Vector3d err = e.error();
      std::fprintf(f.get(),
                   "%.6f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,"
                   "%.4f,%d,%d,%.4f,%.4f\n",
                   e.t, wt.x(), wt.y(), wt.z(), wm.x(), wm.y(), wm.z(), e.bias.x(), e.bias.y(), e.bias.z(),
                   e.multipath.x(), e.multipath.y(), e.multipath.z(), e.noise.x(), e.noise.y(), e.noise.z(),
                   e.outlier.x(), e.outlier.y(), e.outlier.z(), e.blocked_fraction, e.is_outlier ? 1 : 0,
                   e.has_fix ? 1 : 0, e.reported_sigma_h, e.reported_sigma_v);
      sum_sky += e.blocked_fraction;
      sum.sky_blocked_max = std::max(sum.sky_blocked_max, e.blocked_fraction);
      const double mp = e.multipath.head<2>().norm();
      sum.gnss_max_multipath_m = std::max(sum.gnss_max_multipath_m, mp);
      if (e.blocked_fraction < s.gnss.multipath_onset_fraction) {
        sum_open += mp;
        ++sum.epochs_open;
      } else if (e.blocked_fraction >= blocked_from) {
        sum_blocked += mp;
        ++sum.epochs_blocked;
      }
      sensors::GnssFix fix;
      fix.t = e.t;
      if (!e.has_fix) {
        ++sum.gnss_dropouts;
        if (!s.gnss.write_no_fix_rows) continue;
        const double nan = std::numeric_limits<double>::quiet_NaN();
        fix.lat_deg = fix.lon_deg = fix.alt_m = nan;
        fix.cov_m2 = Eigen::Vector3d::Constant(nan);
        fix.status = sensors::GnssStatus::kNoFix;
        fixes.push_back(fix);
        continue;
      }
      const geo::Geodetic g = geo.to_geodetic(wm);  // ellipsoidal height: undulation applied by geo
      fix.lat_deg = g.lat_deg;
      fix.lon_deg = g.lon_deg;
      fix.alt_m = g.h_m;
      fix.cov_m2 = Eigen::Vector3d(e.reported_sigma_h * e.reported_sigma_h, e.reported_sigma_h * e.reported_sigma_h,
                                   e.reported_sigma_v * e.reported_sigma_v);
      fix.status = sensors::GnssStatus::kFix;
      fixes.push_back(fix);
      ++sum.gnss_fixes;
      se_h += err.head<2>().squaredNorm();
      se_3d += err.squaredNorm();
      if (e.is_outlier) {
        ++sum.gnss_outliers;
      } else {
        se_in += err.head<2>().squaredNorm();
        ++inliers;
        sum.gnss_max_offset_h_m = std::max(sum.gnss_max_offset_h_m, err.head<2>().norm());
      }
    }
  }
  writer.write_gnss(fixes);
  if (sum.gnss_fixes > 0) {
    sum.gnss_rmse_h_m = std::sqrt(se_h / sum.gnss_fixes);
    sum.gnss_rmse_3d_m = std::sqrt(se_3d / sum.gnss_fixes);
    sum.outlier_share = static_cast<double>(sum.gnss_outliers) / sum.gnss_fixes;
  }
  if (inliers > 0) sum.gnss_rmse_h_inliers_m = std::sqrt(se_in / inliers);
  if (sum.epochs_open > 0) sum.multipath_mean_open_m = sum_open / sum.epochs_open;
  if (sum.epochs_blocked > 0) sum.multipath_mean_blocked_m = sum_blocked / sum.epochs_blocked;
  if (!epochs.empty()) {
    sum.sky_blocked_mean = sum_sky / epochs.size();
    sum.dropout_share = static_cast<double>(sum.gnss_dropouts) / epochs.size();
  }

  writer.write_truth_trajectory(to_world(truth.sample(s.truth_rate_hz), city.origin));
  writer.close();
  sum.seconds_sensors = sw.seconds();
  sum.dataset_bytes = folder_bytes(opt.out_dir);
  sum.bytes_per_flight_minute = sum.flight_s > 0.0 ? sum.dataset_bytes / (sum.flight_s / 60.0) : 0.0;
  sum.seconds_total = total.seconds();
  write_text((fs::path(opt.out_dir) / "simulation_summary.json").string(), summary_json(sum) + "\n");
  return sum;
}

std::string summary_json(const SimulationSummary& s) {
  nlohmann::ordered_json j;
  j["scenario"] = s.scenario;
  j["seed"] = s.seed;
  j["crs"] = s.crs;
  j["city"] = s.city;
  j["flight_s"] = s.flight_s;
  j["path_length_m"] = s.path_length_m;
  j["trajectory"] = {{"max_speed_mps", s.trajectory.max_speed_mps},
                     {"max_accel_mps2", s.trajectory.max_accel_mps2},
                     {"max_jerk_mps3", s.trajectory.max_jerk_mps3},
                     {"max_yaw_rate_dps", s.trajectory.max_yaw_rate_dps},
                     {"min_height_agl_m", s.trajectory.min_height_agl_m},
                     {"max_height_agl_m", s.trajectory.max_height_agl_m},
                     {"min_clearance_m", s.trajectory.min_clearance_m}};
  j["scans"] = s.scans;
  j["points"] = s.points;
  j["imu_samples"] = s.imu_samples;
  j["imu_saturated"] = s.imu_saturated;
  j["attitude_samples"] = s.attitude_samples;
  j["gnss"] = {{"epochs", s.gnss_epochs},
               {"fixes", s.gnss_fixes},
               {"outliers", s.gnss_outliers},
               {"dropouts", s.gnss_dropouts},
               {"rmse_h_m", s.gnss_rmse_h_m},
               {"rmse_3d_m", s.gnss_rmse_3d_m},
               {"rmse_h_inliers_m", s.gnss_rmse_h_inliers_m},
               {"max_offset_h_m", s.gnss_max_offset_h_m},
               {"max_multipath_m", s.gnss_max_multipath_m},
               {"multipath_mean_open_m", s.multipath_mean_open_m},
               {"multipath_mean_blocked_m", s.multipath_mean_blocked_m},
               {"epochs_open", s.epochs_open},
               {"epochs_blocked", s.epochs_blocked},
               {"sky_blocked_mean", s.sky_blocked_mean},
               {"sky_blocked_max", s.sky_blocked_max},
               {"outlier_share", s.outlier_share},
               {"dropout_share", s.dropout_share}};
  auto buildings_json = [](const auto& list) {
    nlohmann::json a = nlohmann::json::array();
    for (const auto& [id, c] : list) a.push_back({{"id", id}, {"centre_world", {c.x(), c.y()}}});
    return a;
  };
  j["world_changes"] = {{"removed_buildings", buildings_json(s.removed_buildings)},
                        {"added_buildings", buildings_json(s.added_buildings)}};
  j["dataset_bytes"] = s.dataset_bytes;
  j["bytes_per_flight_minute"] = s.bytes_per_flight_minute;
  j["seconds"] = {{"total", s.seconds_total},     {"city", s.seconds_city},
                  {"world", s.seconds_world},     {"trajectory", s.seconds_trajectory},
                  {"model_files", s.seconds_model_files}, {"scans", s.seconds_scans},
                  {"sensors", s.seconds_sensors}};
  return j.dump(2);
}

std::string summary_text(const SimulationSummary& s) {
  char buf[1024];
  std::snprintf(buf, sizeof buf,
                "scenario %s (seed %llu, %s city, %s)\n"
                "  flight      %.1f s, %.0f m path, max %.2f m/s, min clearance %.2f m, %.1f-%.1f m above ground\n"
                "  lidar       %zu scans, %zu points\n"
                "  gnss        %zu fixes: raw RMSE %.2f m horizontal (%.2f m 3D, %.2f m without outliers), max offset "
                "%.2f m, max multipath %.2f m, outliers %.1f %%, drop-outs %.1f %%\n"
                "  dataset     %.1f MB (%.1f MB per minute of flight)\n"
                "  time        %.1f s (city %.1f, world %.1f, trajectory %.1f, model files %.1f, scans %.1f, sensors %.1f)\n",
                s.scenario.c_str(), static_cast<unsigned long long>(s.seed), s.city.c_str(), s.crs.c_str(), s.flight_s,
                s.path_length_m, s.trajectory.max_speed_mps, s.trajectory.min_clearance_m,
                s.trajectory.min_height_agl_m, s.trajectory.max_height_agl_m, s.scans, s.points, s.gnss_fixes,
                s.gnss_rmse_h_m, s.gnss_rmse_3d_m, s.gnss_rmse_h_inliers_m, s.gnss_max_offset_h_m,
                s.gnss_max_multipath_m, 100.0 * s.outlier_share, 100.0 * s.dropout_share, s.dataset_bytes / 1e6,
                s.bytes_per_flight_minute / 1e6, s.seconds_total, s.seconds_city, s.seconds_world,
                s.seconds_trajectory, s.seconds_model_files, s.seconds_scans, s.seconds_sensors);
  return buf;
}

std::string summary_markdown_header() {
  return "| scenario | seed | city | flight [s] | path [m] | scans | points | raw GNSS RMSE h [m] (3D) | "
         "RMSE h w/o outliers [m] | max offset h [m] | max multipath [m] | outlier share | drop-outs | "
         "dataset [MB] (MB/min) | simulation [s] (scans) |\n"
         "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|";
}

std::string summary_markdown_row(const SimulationSummary& s) {
  char buf[1024];
  std::snprintf(buf, sizeof buf,
                "| %s | %llu | %s | %.1f | %.0f | %zu | %.1f M | %.2f (%.2f) | %.2f | %.2f | %.2f | %.1f %% | %.1f %% | "
                "%.0f (%.0f) | %.1f (%.1f) |",
                s.scenario.c_str(), static_cast<unsigned long long>(s.seed), s.city.c_str(), s.flight_s,
                s.path_length_m, s.scans, s.points / 1e6, s.gnss_rmse_h_m, s.gnss_rmse_3d_m, s.gnss_rmse_h_inliers_m,
                s.gnss_max_offset_h_m, s.gnss_max_multipath_m, 100.0 * s.outlier_share, 100.0 * s.dropout_share,
                s.dataset_bytes / 1e6, s.bytes_per_flight_minute / 1e6, s.seconds_total, s.seconds_scans);
  return buf;
}

}  // namespace georeg::sim
