#pragma once
// sensor_msgs/PointCloud2 <-> sensors::PointCloud (issue 9, item 1).
//
// Any layout with float or integer x, y, z is read; the per-point time is the
// first field of `time_fields` that exists: an integer field is nanoseconds
// (Ouster driver `t` uint32, Livox `offset_time`), a float field seconds
// (Velodyne driver `time` float32). Times are relative to the header stamp
// (point_time = relative) or absolute (point_time = absolute, Hesai-style).
// The scan stamp is the header stamp, moved back to the earliest point when a
// point lies before it (Velodyne stamps the end of the sweep), so every
// time_s >= 0 as the dataset requires. Without a time field: an error, or a
// constant-rate time from each point's azimuth (missing_time = azimuth).
// Points with a non-finite coordinate, and the Ouster driver's (0, 0, 0)
// "no return" points, are dropped and counted.
#include <array>
#include <cstddef>
#include <string>
#include <utility>

#include "georeg/bag/ros_messages.h"
#include "georeg/sensors/point_cloud.h"

namespace georeg::bag {

enum class PointTime { kRelative, kAbsolute };
constexpr auto enum_entries(PointTime) {
  return std::array{std::pair{PointTime::kRelative, "relative"}, std::pair{PointTime::kAbsolute, "absolute"}};
}
enum class MissingPointTime { kError, kAzimuth };
constexpr auto enum_entries(MissingPointTime) {
  return std::array{std::pair{MissingPointTime::kError, "error"}, std::pair{MissingPointTime::kAzimuth, "azimuth"}};
}
enum class Rotation { kClockwise, kCounterClockwise };
constexpr auto enum_entries(Rotation) {
  return std::array{std::pair{Rotation::kClockwise, "clockwise"},
                    std::pair{Rotation::kCounterClockwise, "counterclockwise"}};
}

struct PointCloud2Config {
  std::string time_fields = "t,time,timestamp,offset_time";  ///< candidates, first found wins
  std::string ring_fields = "ring,channel,laser_id";
  std::string intensity_fields = "intensity,reflectivity";
  std::string label_field = "label";                          ///< georeg's semantic label (uint8)
  PointTime point_time = PointTime::kRelative;
  MissingPointTime missing_time = MissingPointTime::kError;
  Rotation rotation = Rotation::kClockwise;                   ///< Ouster and Velodyne spin clockwise seen from above
  double scan_period_s = 0.1;                                 ///< one revolution, for missing_time = azimuth
};
template <class V>
void describe(V& v, PointCloud2Config& c) {
  v.field("time_fields", c.time_fields,
          "per-point time field names, comma-separated, first found wins; integer = ns, float = s");
  v.field("ring_fields", c.ring_fields, "ring (laser channel) field names, comma-separated");
  v.field("intensity_fields", c.intensity_fields, "intensity field names, comma-separated");
  v.field("label_field", c.label_field, "semantic label field (uint8, DESIGN.md §5 labels; written by simulate --bag)");
  v.field("point_time", c.point_time, "per-point times relative to the header stamp, or absolute");
  v.field("missing_time", c.missing_time,
          "no time field: error, or time from the point's azimuth at a constant rotation rate");
  v.field("rotation", c.rotation, "spin direction seen from above, for missing_time = azimuth");
  v.field("scan_period_s", c.scan_period_s, "one revolution [s], for missing_time = azimuth").range(1e-3, 10.0);
}

/// A decoded cloud: the scan's points in the sensor frame and its stamp.
struct DecodedCloud {
  double stamp = 0.0;                ///< scan stamp [s] (header stamp or earliest point)
  sensors::PointCloud cloud;         ///< time_s relative to stamp, >= 0
  std::size_t dropped_non_finite = 0;
  std::size_t dropped_no_return = 0; ///< points at exactly (0, 0, 0)
  bool time_from_azimuth = false;
};

/// Decodes one message. Bad layouts (x/y/z missing, a field beyond
/// point_step, data shorter than width * height * point_step, an unknown
/// datatype) throw InputError(source, where, ...) with `where` as given.
DecodedCloud decode_point_cloud2(const MsgPointCloud2& msg, const PointCloud2Config& config,
                                 const std::string& source, const std::string& where);

/// Encodes a scan in the Ouster ROS driver's layout (x y z intensity t
/// reflectivity ring ambient range, 48-byte points) plus georeg's `label`
/// when the cloud has labels: t = round(time_s * 1e9) ns after the stamp.
MsgPointCloud2 encode_ouster_point_cloud2(const sensors::PointCloud& cloud, const MsgHeader& header);

}  // namespace georeg::bag
