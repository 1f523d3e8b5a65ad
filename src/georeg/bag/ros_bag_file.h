#pragma once
// A ROS1 bag file through Debian's librosbag-storage (no roscore, no catkin).
// Every librosbag error comes out as std::runtime_error with its message;
// callers turn it into an InputError naming the file.
#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "georeg/bag/ros_messages.h"

namespace georeg::bag {

/// One topic of a bag: its message type and the messages on it.
struct BagTopic {
  std::string topic;
  std::string type;           ///< e.g. "sensor_msgs/PointCloud2"
  std::size_t messages = 0;
  double first_time = 0.0;    ///< bag (receive) time of the first message [s]
  double last_time = 0.0;     ///< bag time of the last message [s]
};

/// What a read hands to its caller, one callback per message type; a null
/// callback skips that type. `bag_time` is the bag's receive time [s].
struct BagVisitor {
  std::function<void(const std::string& topic, double bag_time, const MsgPointCloud2&)> point_cloud;
  std::function<void(const std::string& topic, double bag_time, const MsgImu&)> imu;
  std::function<void(const std::string& topic, double bag_time, const MsgNavSatFix&)> nav_sat_fix;
  std::function<void(const std::string& topic, double bag_time, const MsgQuaternionStamped&)> quaternion;
  std::function<void(const std::string& topic, double bag_time, const MsgRange&)> range;
};

/// A bag opened for reading.
class BagReader {
 public:
  explicit BagReader(const std::string& path);
  ~BagReader();
  BagReader(const BagReader&) = delete;
  BagReader& operator=(const BagReader&) = delete;

  /// Every topic with its type and message count, sorted by topic name.
  const std::vector<BagTopic>& topics() const;
  /// Bytes of the file.
  std::size_t file_size() const;
  /// Reads the messages of `topics` in bag-time order and calls the visitor's
  /// callback for each one's type. A message of a type the visitor does not
  /// handle (or whose callback is null) is skipped.
  void read(const std::vector<std::string>& topics, const BagVisitor& visitor) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// A bag opened for writing (an existing file is replaced). Messages must be
/// written with non-decreasing bag time per topic (the bag's index wants it).
class BagWriter {
 public:
  explicit BagWriter(const std::string& path);
  ~BagWriter();
  BagWriter(const BagWriter&) = delete;
  BagWriter& operator=(const BagWriter&) = delete;

  void write(const std::string& topic, double bag_time, const MsgPointCloud2& m);
  void write(const std::string& topic, double bag_time, const MsgImu& m);
  void write(const std::string& topic, double bag_time, const MsgNavSatFix& m);
  void write(const std::string& topic, double bag_time, const MsgQuaternionStamped& m);
  void write(const std::string& topic, double bag_time, const MsgRange& m);
  /// Writes the index and closes the file (the destructor does it too, but
  /// swallows errors).
  void close();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace georeg::bag
