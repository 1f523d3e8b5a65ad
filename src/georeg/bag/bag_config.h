#pragma once
// Settings of reading a ROS1 bag into a dataset folder (issue 9): which topic
// is which sensor, which clock stamps a message, how point clouds are decoded.
#include <array>
#include <cstddef>
#include <string>
#include <utility>

#include "georeg/bag/point_cloud2.h"

namespace georeg::bag {

/// Topic of each role; empty = auto-detected by message type (the one topic
/// of that type, or the one with the most messages when several exist).
struct BagTopicsConfig {
  std::string lidar;     ///< sensor_msgs/PointCloud2
  std::string imu;       ///< sensor_msgs/Imu
  std::string gnss;      ///< sensor_msgs/NavSatFix
  std::string attitude;  ///< geometry_msgs/QuaternionStamped (DJI SDK's attitude)
  std::string height;    ///< sensor_msgs/Range (height above ground; listed, not used by the pipeline)
};
template <class V>
void describe(V& v, BagTopicsConfig& c) {
  v.field("lidar", c.lidar, "sensor_msgs/PointCloud2 topic (empty = auto by type)");
  v.field("imu", c.imu, "sensor_msgs/Imu topic (empty = auto by type)");
  v.field("gnss", c.gnss, "sensor_msgs/NavSatFix topic (empty = auto by type)");
  v.field("attitude", c.attitude, "geometry_msgs/QuaternionStamped attitude topic, body -> ENU (empty = auto)");
  v.field("height", c.height, "sensor_msgs/Range height-above-ground topic (empty = auto; listed, not used)");
}

/// Which clock a message's time comes from.
enum class StampSource { kHeader, kBag };
constexpr auto enum_entries(StampSource) {
  return std::array{std::pair{StampSource::kHeader, "header"}, std::pair{StampSource::kBag, "bag"}};
}

/// Where the attitude (body -> ENU) comes from.
enum class AttitudeSource { kAuto, kTopic, kImu, kNone };
constexpr auto enum_entries(AttitudeSource) {
  return std::array{std::pair{AttitudeSource::kAuto, "auto"}, std::pair{AttitudeSource::kTopic, "topic"},
                    std::pair{AttitudeSource::kImu, "imu"}, std::pair{AttitudeSource::kNone, "none"}};
}

struct BagConfig {
  BagTopicsConfig topics;
  StampSource stamp_source = StampSource::kHeader;
  AttitudeSource attitude_source = AttitudeSource::kAuto;
  double duplicate_tolerance_s = 1e-6;  ///< same topic, stamps closer than this: one message (first kept)
  std::size_t reorder_window = 8;       ///< point clouds held back to sort out-of-order stamps
  double origin_rounding_m = 100.0;     ///< auto map origin: first GNSS fix rounded to this [m]
  double gnss_sigma_if_unknown_m = 5.0; ///< NavSatFix with COVARIANCE_TYPE_UNKNOWN: this sigma per axis [m]
  PointCloud2Config point_cloud;
};
template <class V>
void describe(V& v, BagConfig& c) {
  v.section("topics", c.topics, "topic of each sensor");
  v.field("stamp_source", c.stamp_source,
          "message time: header (sensor stamp) or bag (recording time; for drivers with broken stamps)");
  v.field("attitude_source", c.attitude_source,
          "attitude: auto (QuaternionStamped topic, else the Imu orientation when it has one), topic, imu, none");
  v.field("duplicate_tolerance_s", c.duplicate_tolerance_s,
          "two messages of one topic closer than this are one; the later is dropped and counted [s]")
      .range(0.0, 1.0);
  v.field("reorder_window", c.reorder_window,
          "point clouds held back to sort stamps that arrive out of order; an older one is dropped and counted")
      .range(1, 1000);
  v.field("origin_rounding_m", c.origin_rounding_m,
          "without a dataset.yaml: map origin = first GNSS fix in the world CRS rounded to this [m]")
      .range(1.0, 1e5);
  v.field("gnss_sigma_if_unknown_m", c.gnss_sigma_if_unknown_m,
          "NavSatFix without a covariance (type UNKNOWN): standard deviation assumed per axis [m] (metres near "
          "buildings, [P] I)")
      .range(0.01, 1000.0);
  v.section("point_cloud", c.point_cloud, "sensor_msgs/PointCloud2 decoding");
}

}  // namespace georeg::bag
