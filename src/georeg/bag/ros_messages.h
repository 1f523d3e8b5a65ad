#pragma once
// The ROS1 messages georeg reads and writes, as plain structs (no ROS header
// here). Only ros_bag_file.cpp sees Debian's librosbag-storage and message
// headers: they need C++17 (their allocator rebinds are gone in C++20) and
// are heavy, so they compile once, in one file of their own.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace georeg::bag {

/// std_msgs/Header. `stamp` in seconds (ROS time: sec + nsec * 1e-9).
struct MsgHeader {
  std::uint32_t seq = 0;
  double stamp = 0.0;
  std::string frame_id;
};

/// sensor_msgs/PointField; datatype as in the message (1 INT8 ... 8 FLOAT64).
struct MsgPointField {
  std::string name;
  std::uint32_t offset = 0;
  std::uint8_t datatype = 0;
  std::uint32_t count = 1;
};

/// sensor_msgs/PointCloud2.
struct MsgPointCloud2 {
  MsgHeader header;
  std::uint32_t height = 1, width = 0;
  std::vector<MsgPointField> fields;
  bool is_bigendian = false;
  std::uint32_t point_step = 0, row_step = 0;
  std::vector<std::uint8_t> data;
  bool is_dense = false;
};

/// sensor_msgs/Imu. Quaternion as [x, y, z, w]; orientation_covariance[0] = -1
/// means "no orientation" (the message's convention).
struct MsgImu {
  MsgHeader header;
  std::array<double, 4> orientation{0, 0, 0, 1};
  std::array<double, 9> orientation_covariance{};
  std::array<double, 3> angular_velocity{};
  std::array<double, 3> linear_acceleration{};
};

/// sensor_msgs/NavSatFix (status of sensor_msgs/NavSatStatus).
struct MsgNavSatFix {
  MsgHeader header;
  std::int8_t status = 0;
  std::uint16_t service = 1;
  double latitude = 0.0, longitude = 0.0, altitude = 0.0;
  std::array<double, 9> position_covariance{};  ///< ENU, row-major [m^2]
  std::uint8_t position_covariance_type = 0;
};

/// geometry_msgs/QuaternionStamped ([x, y, z, w]).
struct MsgQuaternionStamped {
  MsgHeader header;
  std::array<double, 4> quaternion{0, 0, 0, 1};
};

/// sensor_msgs/Range.
struct MsgRange {
  MsgHeader header;
  float min_range = 0.0f, max_range = 0.0f, range = 0.0f;
};

/// ROS message type names as they appear in a bag's connections.
inline constexpr const char* kPointCloud2Type = "sensor_msgs/PointCloud2";
inline constexpr const char* kImuType = "sensor_msgs/Imu";
inline constexpr const char* kNavSatFixType = "sensor_msgs/NavSatFix";
inline constexpr const char* kQuaternionStampedType = "geometry_msgs/QuaternionStamped";
inline constexpr const char* kRangeType = "sensor_msgs/Range";

}  // namespace georeg::bag
