#pragma once
// Simulated spinning LiDAR (default: Ouster OS-0-128): every column is fired
// at its own time and pose (motion distortion), with range noise, min / max
// range, drop-outs, intensity and a segmentation network's label confusion.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "georeg/sensors/point_cloud.h"
#include "georeg/sim/ouster_metadata.h"
#include "georeg/sim/raycaster.h"

namespace georeg::sim {

struct LidarConfig {
  int columns = 0;                     ///< columns per scan; 0 = the metadata's (1024); 512 / 1024 / 2048
  double rate_hz = 0.0;                ///< scans per second; 0 = the metadata's (10)
  double min_range_m = 0.5;            ///< closer returns are discarded [m] (OS-0 blind zone)
  double max_range_m = 75.0;           ///< no return beyond [m]
  double range_noise_sigma_m = 0.02;   ///< σ of the Gaussian range noise [m]
  double range_noise_per_m = 0.0;      ///< additional σ per metre of range
  double dropout_probability = 0.01;   ///< random loss of a return
  double grazing_cos_min = 0.03;       ///< returns with |cos incidence| below this are lost
  double dark_range_factor = 0.5;      ///< r_max = max_range_m·(f + (1 − f)·√ρ) for reflectivity ρ: f is a black surface's share
  double label_confusion_rate = 0.05;  ///< chance that a point's label is replaced
  /// Confusion weights, row = true label, column = reported label (DESIGN.md §5
  /// order: unknown ground building vegetation person vehicle other); a
  /// confused point takes a label drawn from its row (the diagonal is ignored).
  std::vector<double> confusion_weights = {
      // unk  grnd bldg  veg  pers  veh  other
      0.0, 1.0, 1.0, 1.0, 0.0, 0.0, 1.0,   // unknown
      1.0, 0.0, 1.0, 4.0, 0.2, 0.5, 1.0,   // ground: grass↔vegetation, kerbs↔building
      1.0, 1.0, 0.0, 2.0, 0.1, 0.5, 3.0,   // building: façade greenery, poles/fences
      1.0, 3.0, 2.0, 0.0, 0.5, 0.3, 1.5,   // vegetation
      0.5, 1.0, 0.5, 2.0, 0.0, 1.0, 3.0,   // person
      0.5, 1.0, 2.0, 0.5, 0.5, 0.0, 2.0,   // vehicle
      1.0, 1.0, 3.0, 2.0, 0.5, 1.0, 0.0};  // other
  /// Surface reflectivity per label (0..1) for the intensity channel and the
  /// dark-target range limit.
  std::vector<double> label_reflectivity = {0.3, 0.15, 0.35, 0.6, 0.3, 0.5, 0.4};
  double intensity_noise = 0.1;        ///< relative σ of the intensity
  bool sensor_frame = true;            ///< output in Ouster's sensor frame (else its lidar frame)
};

template <class V>
void describe(V& v, LidarConfig& c) {
  v.field("columns", c.columns, "columns per scan; 0 = from the sensor metadata (OS-0-128: 1024)")
      .range(0, 16384);
  v.field("rate_hz", c.rate_hz, "scan rate [Hz]; 0 = from the sensor metadata (10)").range(0.0, 100.0);
  v.field("min_range_m", c.min_range_m, "returns closer than this are discarded [m]").range(0.0, 100.0);
  v.field("max_range_m", c.max_range_m, "no return beyond this range [m]").range(0.1, 10000.0);
  v.field("range_noise_sigma_m", c.range_noise_sigma_m, "sigma of the range noise [m] (OS-0: ~2 cm)")
      .range(0.0, 10.0);
  v.field("range_noise_per_m", c.range_noise_per_m, "additional range noise sigma per metre of range")
      .range(0.0, 1.0);
  v.field("dropout_probability", c.dropout_probability, "chance of a random lost return").range(0.0, 1.0);
  v.field("grazing_cos_min", c.grazing_cos_min, "returns at |cos incidence| below this are lost")
      .range(0.0, 1.0);
  v.field("dark_range_factor", c.dark_range_factor,
          "max range on a black surface as a fraction of max_range_m (scales with reflectivity)")
      .range(0.0, 1.0);
  v.field("label_confusion_rate", c.label_confusion_rate,
          "chance that a point's label is replaced by a plausible wrong one").range(0.0, 1.0);
  v.field("confusion_weights", c.confusion_weights,
          "7x7 row-major weights: row true label, column reported label (labels in DESIGN.md 5 order)")
      .range(0.0, 1.0e6);
  v.field("label_reflectivity", c.label_reflectivity, "reflectivity per label (7 values, 0..1)").range(0.0, 1.0);
  v.field("intensity_noise", c.intensity_noise, "relative sigma of the intensity").range(0.0, 10.0);
  v.field("sensor_frame", c.sensor_frame,
          "points in Ouster's sensor frame (lidar_to_sensor_transform applied), else in its lidar frame");
}

/// Throws std::invalid_argument naming the field for an invalid config.
void validate(const LidarConfig& c);

/// Counters of one simulated scan.
struct ScanStats {
  std::size_t rays = 0;
  std::size_t returns = 0;           ///< points output
  std::size_t no_hit = 0;            ///< nothing within range (sky, too far, too dark)
  std::size_t below_min_range = 0;
  std::size_t dropped_random = 0;
  std::size_t dropped_grazing = 0;
  std::size_t labels_confused = 0;
  std::array<std::size_t, sensors::kNumLabels> true_label_counts{};  ///< of the output points, before confusion
  double seconds = 0.0;              ///< wall time of the call

  void add(const ScanStats& o);
};

/// T_map_frame at absolute time t, where "frame" is the frame the points are
/// output in (Ouster sensor frame, or lidar frame when !config.sensor_frame).
using PoseFunction = std::function<Eigen::Isometry3d(double)>;

/// One scan. Column j is fired at stamp + j / (columns · rate) with the pose
/// pose_fn(that time) (evaluated once per column, sequentially, so pose_fn
/// needs not be thread-safe); all rings of a column fire together. Output:
/// points in the sensor (or lidar) frame at their own column's pose, with
/// time_s (since stamp, 0 ≤ t < 1/rate), ring, intensity (0..255,
/// reflectivity-like), label (after confusion). Column-major order (column,
/// then ring). Moving objects stay where the caster's last set_time() put
/// them. Deterministic for a seed, independent of the thread count (TBB over columns).
sensors::PointCloud simulate_scan(const RayCaster& caster, const OusterBeams& beams, const LidarConfig& config,
                                  double stamp, const PoseFunction& pose_fn, std::uint64_t seed,
                                  ScanStats* stats = nullptr);

/// Per-point true labels (before confusion) are returned here when not null,
/// aligned with the output points; otherwise as simulate_scan.
sensors::PointCloud simulate_scan(const RayCaster& caster, const OusterBeams& beams, const LidarConfig& config,
                                  double stamp, const PoseFunction& pose_fn, std::uint64_t seed,
                                  ScanStats* stats, std::vector<std::uint8_t>* true_labels);

/// The column index of a point with the given time offset (inverse of the
/// column timing of simulate_scan).
int column_of_time(const OusterBeams& beams, const LidarConfig& config, double time_offset_s);

}  // namespace georeg::sim
