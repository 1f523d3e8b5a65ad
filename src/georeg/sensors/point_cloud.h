#pragma once
// A LiDAR point cloud as parallel arrays (structure of arrays).
#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

namespace georeg::sensors {

/// Per-point semantic labels (DESIGN.md §5).
enum class Label : std::uint8_t {
  kUnknown = 0,
  kGround = 1,
  kBuilding = 2,
  kVegetation = 3,
  kPerson = 4,
  kVehicle = 5,
  kOther = 6,
};
inline constexpr int kNumLabels = 7;
const char* label_name(Label l);

/// Points of one scan or map. `xyz` is mandatory; every other array is either
/// empty (field absent) or has exactly `xyz.size()` entries.
struct PointCloud {
  std::vector<Eigen::Vector3f> xyz;      ///< position [m], in the cloud's frame
  std::vector<float> time_s;             ///< per-point time offset since the scan stamp [s]
  std::vector<std::uint16_t> ring;       ///< laser ring / channel index
  std::vector<float> intensity;          ///< return intensity [sensor units]
  std::vector<std::uint8_t> label;       ///< Label per point

  std::size_t size() const { return xyz.size(); }
  bool empty() const { return xyz.empty(); }
  bool has_time() const { return !time_s.empty(); }
  bool has_ring() const { return !ring.empty(); }
  bool has_intensity() const { return !intensity.empty(); }
  bool has_label() const { return !label.empty(); }

  void reserve(std::size_t n);
  void clear();
  /// Appends point i of `other` (fields absent in `other` are left out here too).
  void push_back_from(const PointCloud& other, std::size_t i);
  /// Throws std::invalid_argument naming the field whose size differs from xyz.
  void check_consistent() const;
  /// Removes points with a non-finite coordinate; returns how many were removed.
  std::size_t drop_non_finite();
};

}  // namespace georeg::sensors
