#include "georeg/filter/semantic_filter.h"

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "georeg/common/error.h"
#include "georeg/filter/geometric_classifier.h"

namespace georeg::filter {

using sensors::Label;

const char* mode_name(FilterMode m) {
  for (const auto& [mode, name] : enum_entries(FilterMode{}))
    if (mode == m) return name;
  return "?";
}

namespace {
constexpr const char* kConfigSource = "filter config";

void require(bool ok, const std::string& field, const std::string& expected, double value) {
  if (!ok) throw InputError(kConfigSource, InputError::field(field), expected + ", got " + std::to_string(value));
}

/// Rotation R with R * u = +z for a unit vector u (shortest arc; half a turn
/// about x when u = -z).
Eigen::Matrix3f rotation_up_to_z(const Eigen::Vector3f& u) {
  const Eigen::Vector3f axis = u.cross(Eigen::Vector3f::UnitZ());
  const float s = axis.norm(), c = u.z();
  if (s < 1e-7f) return c > 0 ? Eigen::Matrix3f::Identity() : Eigen::Matrix3f(Eigen::AngleAxisf(std::numbers::pi_v<float>, Eigen::Vector3f::UnitX()));
  return Eigen::AngleAxisf(std::atan2(s, c), axis / s).toRotationMatrix();
}

bool keep(Label l, const FilterConfig& c) {
  return (c.keep_ground && l == Label::kGround) || (c.keep_building && l == Label::kBuilding);
}
}  // namespace

void validate(const FilterConfig& c) {
  const GeometricConfig& g = c.geometric;
  require(g.voxel_size_m > 0 && std::isfinite(g.voxel_size_m), "geometric.voxel_size_m", "expected > 0", g.voxel_size_m);
  require(g.neighbourhood_voxels >= 0 && g.neighbourhood_voxels <= 3, "geometric.neighbourhood_voxels",
          "expected 0..3", g.neighbourhood_voxels);
  require(g.min_neighbourhood_points >= 3, "geometric.min_neighbourhood_points", "expected >= 3",
          g.min_neighbourhood_points);
  require(g.min_voxel_points >= 3, "geometric.min_voxel_points", "expected >= 3", g.min_voxel_points);
  require(g.ground_always_m >= 0, "geometric.ground_always_m", "expected >= 0", g.ground_always_m);
  require(g.max_thickness_m >= 0, "geometric.max_thickness_m", "expected >= 0", g.max_thickness_m);
  require(g.max_thickness_ratio >= 0 && g.max_thickness_ratio <= 1, "geometric.max_thickness_ratio",
          "expected [0, 1]", g.max_thickness_ratio);
  require(g.min_width_ratio >= 0 && g.min_width_ratio <= 1, "geometric.min_width_ratio", "expected [0, 1]",
          g.min_width_ratio);
  require(g.ground_cell_m > 0 && std::isfinite(g.ground_cell_m), "geometric.ground_cell_m", "expected > 0",
          g.ground_cell_m);
  require(g.ground_height_m >= 0, "geometric.ground_height_m", "expected >= 0", g.ground_height_m);
  require(g.ground_max_slope >= 0 && std::isfinite(g.ground_max_slope), "geometric.ground_max_slope",
          "expected >= 0", g.ground_max_slope);
  require(g.segment_max_angle_deg >= 0 && g.segment_max_angle_deg <= 90, "geometric.segment_max_angle_deg",
          "expected [0, 90]", g.segment_max_angle_deg);
  require(g.segment_max_offset_m >= 0, "geometric.segment_max_offset_m", "expected >= 0", g.segment_max_offset_m);
  require(g.building_max_thickness_m >= 0, "geometric.building_max_thickness_m", "expected >= 0",
          g.building_max_thickness_m);
  require(g.building_min_purity >= 0 && g.building_min_purity <= 1, "geometric.building_min_purity",
          "expected [0, 1]", g.building_min_purity);
  require(g.building_min_points >= 1, "geometric.building_min_points", "expected >= 1", g.building_min_points);
  require(g.snap_distance_m >= 0, "geometric.snap_distance_m", "expected >= 0", g.snap_distance_m);
  require(g.ground_max_normal_angle_deg >= 0 && g.ground_max_normal_angle_deg <= 90,
          "geometric.ground_max_normal_angle_deg", "expected [0, 90]", g.ground_max_normal_angle_deg);
}

std::vector<Label> classify(const sensors::PointCloud& cloud, const Eigen::Vector3f& up, const FilterConfig& config,
                            FilterStats* stats) {
  validate(config);
  cloud.check_consistent();
  FilterStats st;
  st.input_points = cloud.size();
  const bool use_labels = config.mode == FilterMode::kLabels || (config.mode == FilterMode::kAuto && cloud.has_label());
  st.mode_used = use_labels ? FilterMode::kLabels : FilterMode::kGeometric;
  if (use_labels && !cloud.has_label())
    throw InputError("point cloud", InputError::field("label"),
                     "filter mode 'labels' needs per-point labels; this cloud has none (use mode auto or geometric)");

  const std::size_t n = cloud.size();
  std::vector<std::uint8_t> valid(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    valid[i] = cloud.xyz[i].allFinite() ? 1 : 0;
    st.non_finite += valid[i] ? 0 : 1;
  }

  std::vector<Label> out(n, Label::kUnknown);
  if (use_labels) {
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint8_t l = cloud.label[i];
      if (l >= sensors::kNumLabels)
        throw InputError("point cloud", InputError::field("label") + " of point " + std::to_string(i),
                         "expected a label 0..6 (DESIGN.md 5), got " + std::to_string(l));
      if (valid[i]) out[i] = static_cast<Label>(l);
    }
  } else {
    if (!up.allFinite() || !(up.norm() > 0))
      throw std::invalid_argument("filter::classify: the up direction must be finite and non-zero");
    // Gravity-aligned copy: the classifier's z is up.
    const Eigen::Matrix3f R = rotation_up_to_z(up.normalized());
    std::vector<Eigen::Vector3f> level(n);
    for (std::size_t i = 0; i < n; ++i) level[i] = valid[i] ? Eigen::Vector3f(R * cloud.xyz[i]) : Eigen::Vector3f::Zero();
    std::size_t out_of_range = 0;
    out = classify_points(level, valid, config.geometric, &st, &out_of_range);
    st.out_of_range = out_of_range;
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!valid[i]) continue;
    if (out[i] == Label::kGround)
      ++st.ground;
    else if (out[i] == Label::kBuilding)
      ++st.building;
    else if (out[i] != Label::kUnknown || use_labels)
      ++st.clutter;
  }
  for (std::size_t i = 0; i < n; ++i) st.kept += keep(out[i], config) ? 1 : 0;
  if (stats) *stats = st;
  return out;
}

std::vector<std::uint8_t> keep_mask(const sensors::PointCloud& cloud, const Eigen::Vector3f& up,
                                    const FilterConfig& config, FilterStats* stats) {
  const std::vector<Label> cls = classify(cloud, up, config, stats);
  std::vector<std::uint8_t> mask(cls.size(), 0);
  for (std::size_t i = 0; i < cls.size(); ++i) mask[i] = keep(cls[i], config) ? 1 : 0;
  return mask;
}

std::vector<std::uint8_t> keep_mask(const sensors::PointCloud& cloud, const FilterConfig& config, FilterStats* stats) {
  return keep_mask(cloud, Eigen::Vector3f::UnitZ(), config, stats);
}

sensors::PointCloud apply_mask(const sensors::PointCloud& cloud, const std::vector<std::uint8_t>& mask) {
  if (mask.size() != cloud.size())
    throw std::invalid_argument("filter::apply_mask: mask has " + std::to_string(mask.size()) + " entries, cloud " +
                                std::to_string(cloud.size()) + " points");
  std::size_t k = 0;
  for (std::uint8_t m : mask) k += m ? 1 : 0;
  sensors::PointCloud out;
  out.reserve(k);
  for (std::size_t i = 0; i < cloud.size(); ++i)
    if (mask[i]) out.push_back_from(cloud, i);
  return out;
}

sensors::PointCloud filter_cloud(const sensors::PointCloud& cloud, const Eigen::Vector3f& up,
                                 const FilterConfig& config, FilterStats* stats) {
  return apply_mask(cloud, keep_mask(cloud, up, config, stats));
}

sensors::PointCloud filter_cloud(const sensors::PointCloud& cloud, const FilterConfig& config, FilterStats* stats) {
  return filter_cloud(cloud, Eigen::Vector3f::UnitZ(), config, stats);
}

}  // namespace georeg::filter
