// Spinning LiDAR simulation (Ouster beam model, per-column timing and pose).
#include "georeg/sim/lidar_model.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "georeg/sim/sim_random.h"

namespace georeg::sim {
namespace {

enum RayStatus : std::uint8_t { kReturn = 0, kNoHit, kBelowMin, kDropRandom, kDropGrazing };

int effective_columns(const OusterBeams& b, const LidarConfig& c) { return c.columns > 0 ? c.columns : b.columns; }
double effective_rate(const OusterBeams& b, const LidarConfig& c) { return c.rate_hz > 0.0 ? c.rate_hz : b.rate_hz; }

}  // namespace

void validate(const LidarConfig& c) {
  auto fail = [](const std::string& field, const std::string& what) {
    throw std::invalid_argument("lidar config: field '" + field + "': " + what);
  };
  if (c.columns < 0) fail("columns", "expected >= 0");
  if (c.rate_hz < 0.0 || !std::isfinite(c.rate_hz)) fail("rate_hz", "expected >= 0");
  if (!(c.min_range_m >= 0.0)) fail("min_range_m", "expected >= 0");
  if (!(c.max_range_m > c.min_range_m)) fail("max_range_m", "expected > min_range_m");
  if (!(c.range_noise_sigma_m >= 0.0)) fail("range_noise_sigma_m", "expected >= 0");
  if (!(c.range_noise_per_m >= 0.0)) fail("range_noise_per_m", "expected >= 0");
  if (!(c.dropout_probability >= 0.0 && c.dropout_probability <= 1.0)) fail("dropout_probability", "expected [0, 1]");
  if (!(c.grazing_cos_min >= 0.0 && c.grazing_cos_min <= 1.0)) fail("grazing_cos_min", "expected [0, 1]");
  if (!(c.dark_range_factor >= 0.0 && c.dark_range_factor <= 1.0)) fail("dark_range_factor", "expected [0, 1]");
  if (!(c.label_confusion_rate >= 0.0 && c.label_confusion_rate <= 1.0)) fail("label_confusion_rate", "expected [0, 1]");
  if (c.confusion_weights.size() != static_cast<std::size_t>(sensors::kNumLabels * sensors::kNumLabels))
    fail("confusion_weights", "expected 49 values (7x7)");
  for (int r = 0; r < sensors::kNumLabels; ++r) {
    double s = 0.0;
    for (int k = 0; k < sensors::kNumLabels; ++k) {
      const double w = c.confusion_weights[static_cast<std::size_t>(r * sensors::kNumLabels + k)];
      if (!(w >= 0.0) || !std::isfinite(w)) fail("confusion_weights", "expected finite weights >= 0");
      if (k != r) s += w;
    }
    if (s <= 0.0) fail("confusion_weights", "row " + std::to_string(r) + " has no off-diagonal weight");
  }
  if (c.label_reflectivity.size() != static_cast<std::size_t>(sensors::kNumLabels))
    fail("label_reflectivity", "expected 7 values");
  for (double r : c.label_reflectivity)
    if (!(r >= 0.0 && r <= 1.0)) fail("label_reflectivity", "expected values in [0, 1]");
  if (!(c.intensity_noise >= 0.0)) fail("intensity_noise", "expected >= 0");
}

void ScanStats::add(const ScanStats& o) {
  rays += o.rays;
  returns += o.returns;
  no_hit += o.no_hit;
  below_min_range += o.below_min_range;
  dropped_random += o.dropped_random;
  dropped_grazing += o.dropped_grazing;
  labels_confused += o.labels_confused;
  for (int i = 0; i < sensors::kNumLabels; ++i) true_label_counts[static_cast<std::size_t>(i)] += o.true_label_counts[static_cast<std::size_t>(i)];
  seconds += o.seconds;
}

int column_of_time(const OusterBeams& beams, const LidarConfig& config, double t) {
  const int W = effective_columns(beams, config);
  const double rate = effective_rate(beams, config);
  return std::clamp(static_cast<int>(std::lround(t * W * rate)), 0, W - 1);
}

sensors::PointCloud simulate_scan(const RayCaster& caster, const OusterBeams& beams, const LidarConfig& config,
                                  double stamp, const PoseFunction& pose_fn, std::uint64_t seed, ScanStats* stats) {
  return simulate_scan(caster, beams, config, stamp, pose_fn, seed, stats, nullptr);
}

sensors::PointCloud simulate_scan(const RayCaster& caster, const OusterBeams& beams, const LidarConfig& config,
                                  double stamp, const PoseFunction& pose_fn, std::uint64_t seed, ScanStats* stats,
                                  std::vector<std::uint8_t>* true_labels) {
  const auto t_start = std::chrono::steady_clock::now();
  validate(config);
  const int W = effective_columns(beams, config);
  const double rate = effective_rate(beams, config);
  const int R = beams.rings();
  if (W <= 0 || !(rate > 0.0)) throw std::invalid_argument("simulate_scan: columns and rate must be positive");
  if (R <= 0) throw std::invalid_argument("simulate_scan: the beam table is empty");
  if (!pose_fn) throw std::invalid_argument("simulate_scan: no pose function");

  OusterBeams b = beams;
  b.columns = W;
  const double dt_col = 1.0 / (W * rate);
  const double n_m = b.lidar_origin_to_beam_origin_mm * 1e-3;
  const Eigen::Isometry3d T_out_lidar = config.sensor_frame ? b.lidar_to_sensor : Eigen::Isometry3d::Identity();

  // Beam directions at encoder angle 0 (column 0 is at θ_e = 2π ≡ 0); column
  // j's are these rotated by θ_e(j) about z ([Ouster] "Lidar Range to XYZ").
  std::vector<Eigen::Vector3d> base_dir(static_cast<std::size_t>(R));
  for (int i = 0; i < R; ++i) {
    const double az = -2.0 * std::numbers::pi * b.azimuth_deg[static_cast<std::size_t>(i)] / 360.0;
    const double el = 2.0 * std::numbers::pi * b.altitude_deg[static_cast<std::size_t>(i)] / 360.0;
    base_dir[static_cast<std::size_t>(i)] = {std::cos(az) * std::cos(el), std::sin(az) * std::cos(el), std::sin(el)};
  }

  // Poses, sequentially (pose_fn needs not be thread-safe): T_map_lidar per column.
  std::vector<Eigen::Isometry3d> T_map_lidar(static_cast<std::size_t>(W));
  for (int j = 0; j < W; ++j) T_map_lidar[static_cast<std::size_t>(j)] = pose_fn(stamp + j * dt_col) * T_out_lidar;

  const std::size_t N = static_cast<std::size_t>(W) * static_cast<std::size_t>(R);
  // Scratch per calling thread, reused across scans (no page faults per scan).
  // Only entries with status kReturn are read back, and status is written for every ray.
  // (The TBB workers must use the caller's buffers: thread_local names inside
  // the lambda would refer to the worker's own, so bind references here.)
  thread_local std::vector<Eigen::Vector3f> tl_xyz;
  thread_local std::vector<float> tl_inten;
  thread_local std::vector<std::uint8_t> tl_label, tl_truth, tl_status, tl_confused;
  std::vector<Eigen::Vector3f>& xyz = tl_xyz;
  std::vector<float>& inten = tl_inten;
  std::vector<std::uint8_t>&label = tl_label, &truth = tl_truth, &status = tl_status, &confused = tl_confused;
  for (auto* v : {&label, &truth, &status, &confused}) v->resize(N);
  xyz.resize(N);
  inten.resize(N);


  const double max_r = config.max_range_m;
  const double f_dark = config.dark_range_factor;
  const double p_conf = config.label_confusion_rate;

  tbb::parallel_for(tbb::blocked_range<int>(0, W, 8), [&](const tbb::blocked_range<int>& range) {
    std::vector<Eigen::Vector3f> org(static_cast<std::size_t>(R)), dir(static_cast<std::size_t>(R));
    std::vector<RayCaster::Hit> hits(static_cast<std::size_t>(R));
    for (int j = range.begin(); j != range.end(); ++j) {
      const Eigen::Isometry3d& T = T_map_lidar[static_cast<std::size_t>(j)];
      const double th = encoder_angle_rad(b, j);
      const Eigen::Matrix3d Rz = Eigen::AngleAxisd(th, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      const Eigen::Matrix3d R_map = T.linear() * Rz;
      // Beam origin n·(cos θ_e, sin θ_e, 0) in the lidar frame.
      const Eigen::Vector3f o_map = (T * (Rz * Eigen::Vector3d(n_m, 0.0, 0.0))).cast<float>();
      for (int i = 0; i < R; ++i) {
        org[static_cast<std::size_t>(i)] = o_map;
        dir[static_cast<std::size_t>(i)] = (R_map * base_dir[static_cast<std::size_t>(i)]).cast<float>().normalized();
      }
      caster.cast(org.data(), dir.data(), static_cast<std::size_t>(R), static_cast<float>(max_r), hits.data());

      const Eigen::Vector3d o_lidar = Rz * Eigen::Vector3d(n_m, 0.0, 0.0);
      const std::uint64_t column_seed = substream(seed, static_cast<std::uint64_t>(j));
      for (int i = 0; i < R; ++i) {
        const std::size_t k = static_cast<std::size_t>(j) * static_cast<std::size_t>(R) + static_cast<std::size_t>(i);
        const RayCaster::Hit& h = hits[static_cast<std::size_t>(i)];
        if (!h.hit) {
          status[k] = kNoHit;
          continue;
        }
        // Every ray owns its random stream (seed, column, ring): its noise does
        // not depend on the other rays, the thread count or the order of work.
        SplitMix rng(substream(column_seed, static_cast<std::uint64_t>(i)));
        const double u_drop = rng.uniform();
        const int true_l = static_cast<int>(h.label);
        const double rho = config.label_reflectivity[static_cast<std::size_t>(true_l)];
        const double r_true = h.range + n_m;  // Ouster range includes the beam-origin offset
        // Dark targets are lost earlier (received power ∝ ρ / r²).
        if (r_true > max_r * (f_dark + (1.0 - f_dark) * std::sqrt(rho))) {
          status[k] = kNoHit;
          continue;
        }
        if (h.cos_incidence < config.grazing_cos_min) {
          status[k] = kDropGrazing;
          continue;
        }
        if (u_drop < config.dropout_probability) {
          status[k] = kDropRandom;
          continue;
        }
        const double sigma = config.range_noise_sigma_m + config.range_noise_per_m * r_true;
        const double g_range = rng.normal(), g_int = rng.normal();  // one Box-Muller pair
        const double r_meas = r_true + sigma * g_range;
        if (r_meas < config.min_range_m || r_meas <= n_m) {
          status[k] = kBelowMin;
          continue;
        }
        status[k] = kReturn;
        confused[k] = 0;
        const Eigen::Vector3d d_lidar = Rz * base_dir[static_cast<std::size_t>(i)];
        const Eigen::Vector3d p_lidar = o_lidar + (r_meas - n_m) * d_lidar;
        xyz[k] = (T_out_lidar * p_lidar).cast<float>();
        truth[k] = static_cast<std::uint8_t>(true_l);
        int out_l = true_l;
        if (rng.uniform() < p_conf) {
          const double u_label = rng.uniform();
          // A segmentation network's mistake: a plausible wrong label from the row of the true one.
          const double* row = &config.confusion_weights[static_cast<std::size_t>(true_l * sensors::kNumLabels)];
          double total = 0.0;
          for (int c = 0; c < sensors::kNumLabels; ++c)
            if (c != true_l) total += row[c];
          double x = u_label * total;
          for (int c = 0; c < sensors::kNumLabels; ++c) {
            if (c == true_l) continue;
            out_l = c;
            x -= row[c];
            if (x < 0.0) break;
          }
          confused[k] = out_l != true_l;
        }
        label[k] = static_cast<std::uint8_t>(out_l);
        const double cosi = std::clamp(static_cast<double>(h.cos_incidence), 0.0, 1.0);
        const double I = 255.0 * rho * (0.3 + 0.7 * cosi) * (1.0 + config.intensity_noise * g_int);
        inten[k] = static_cast<float>(std::clamp(I, 0.0, 255.0));
      }
    }
  });

  // Compact in column-major order (deterministic).
  sensors::PointCloud cloud;
  std::size_t n_ret = 0;
  for (std::size_t k = 0; k < N; ++k) n_ret += status[k] == kReturn;
  cloud.reserve(n_ret);
  if (true_labels) {
    true_labels->clear();
    true_labels->reserve(n_ret);
  }
  ScanStats s;
  s.rays = N;
  for (std::size_t k = 0; k < N; ++k) {
    switch (status[k]) {
      case kNoHit: ++s.no_hit; continue;
      case kBelowMin: ++s.below_min_range; continue;
      case kDropRandom: ++s.dropped_random; continue;
      case kDropGrazing: ++s.dropped_grazing; continue;
      default: break;
    }
    const int j = static_cast<int>(k / static_cast<std::size_t>(R));
    const int i = static_cast<int>(k % static_cast<std::size_t>(R));
    cloud.xyz.push_back(xyz[k]);
    cloud.time_s.push_back(static_cast<float>(j * dt_col));
    cloud.ring.push_back(static_cast<std::uint16_t>(i));
    cloud.intensity.push_back(inten[k]);
    cloud.label.push_back(label[k]);
    if (true_labels) true_labels->push_back(truth[k]);
    ++s.true_label_counts[truth[k]];
    s.labels_confused += confused[k];
  }
  s.returns = cloud.size();
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  if (stats) *stats = s;
  return cloud;
}

}  // namespace georeg::sim
