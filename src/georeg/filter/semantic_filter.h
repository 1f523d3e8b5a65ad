#pragma once
// The scan filter of [P] III-B: "we filter out clutter and retain only ground
// and building points". With per-point labels (a segmentation network, or the
// simulator) the labels decide; without labels the geometric classifier of
// geometric_classifier.h does. Non-finite points are always dropped and counted.
#include <Eigen/Core>

#include <cstdint>
#include <vector>

#include "georeg/filter/filter_config.h"
#include "georeg/sensors/point_cloud.h"

namespace georeg::filter {

/// Checks a programmatic config (YAML input is range-checked on loading):
/// throws InputError naming the field and what was expected.
void validate(const FilterConfig& config);

/// Per-point class: kGround / kBuilding / another label (dropped), kUnknown for
/// non-finite points. `up` is the direction against gravity in the cloud's
/// frame (geometric mode; e.g. the body attitude's z axis expressed in the
/// lidar frame); it need not be unit length but must be finite and non-zero.
/// Labels mode: the labels themselves (values must be 0..6, else InputError).
std::vector<sensors::Label> classify(const sensors::PointCloud& cloud, const Eigen::Vector3f& up,
                                     const FilterConfig& config, FilterStats* stats = nullptr);

/// mask[i] = 1 when point i is kept (ground with keep_ground, building with
/// keep_building). Empty cloud -> empty mask. Mode labels on a cloud without
/// labels -> InputError (field 'label').
std::vector<std::uint8_t> keep_mask(const sensors::PointCloud& cloud, const Eigen::Vector3f& up,
                                    const FilterConfig& config, FilterStats* stats = nullptr);
/// As above with up = +z of the cloud's frame (a level sensor, or a gravity-aligned frame).
std::vector<std::uint8_t> keep_mask(const sensors::PointCloud& cloud, const FilterConfig& config,
                                    FilterStats* stats = nullptr);

/// The kept points (every per-point field carried along).
sensors::PointCloud filter_cloud(const sensors::PointCloud& cloud, const Eigen::Vector3f& up,
                                 const FilterConfig& config, FilterStats* stats = nullptr);
sensors::PointCloud filter_cloud(const sensors::PointCloud& cloud, const FilterConfig& config,
                                 FilterStats* stats = nullptr);

/// The points with mask[i] != 0 (mask.size() must equal cloud.size()).
sensors::PointCloud apply_mask(const sensors::PointCloud& cloud, const std::vector<std::uint8_t>& mask);

}  // namespace georeg::filter
