// The only file that includes ROS headers (compiled as C++17, see
// CMakeLists.txt). Converts between the ROS message classes and the plain
// structs of ros_messages.h.
#include "georeg/bag/ros_bag_file.h"

#include <geometry_msgs/QuaternionStamped.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/NavSatFix.h>
#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/Range.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <stdexcept>

namespace georeg::bag {
namespace {

// The double nearest to sec.nsec (ros::Time::toSec() adds nsec * 1e-9, which
// is off by an ulp, e.g. 0.30000000000000004): a stamp written from a double
// parsed from 9 decimals reads back as that same double.
double ros_time_seconds(const ros::Time& t) {
  char text[32];
  std::snprintf(text, sizeof text, "%u.%09u", t.sec, t.nsec);
  return std::strtod(text, nullptr);
}

MsgHeader header_from_ros(const std_msgs::Header& h) {
  MsgHeader out;
  out.seq = h.seq;
  out.stamp = ros_time_seconds(h.stamp);
  out.frame_id = h.frame_id;
  return out;
}

std_msgs::Header header_to_ros(const MsgHeader& h) {
  std_msgs::Header out;
  out.seq = h.seq;
  out.stamp = ros::Time(h.stamp);
  out.frame_id = h.frame_id;
  return out;
}

template <class Array>
void copy_quaternion(const geometry_msgs::Quaternion& q, Array& out) {
  out = {q.x, q.y, q.z, q.w};
}
geometry_msgs::Quaternion quaternion_to_ros(const std::array<double, 4>& q) {
  geometry_msgs::Quaternion out;
  out.x = q[0];
  out.y = q[1];
  out.z = q[2];
  out.w = q[3];
  return out;
}

// ros::Time rejects negative times; a bag time below zero is a caller error.
ros::Time bag_time_to_ros(double t) {
  if (!(t >= 0.0)) throw std::runtime_error("bag time " + std::to_string(t) + " s is negative or NaN");
  return ros::Time(t);
}

}  // namespace

struct BagReader::Impl {
  rosbag::Bag bag;
  std::vector<BagTopic> topics;
  std::size_t size = 0;
};

BagReader::BagReader(const std::string& path) : impl_(std::make_unique<Impl>()) {
  try {
    impl_->bag.open(path, rosbag::bagmode::Read);
    impl_->size = static_cast<std::size_t>(std::filesystem::file_size(path));
    rosbag::View view(impl_->bag);
    std::map<std::string, BagTopic> by_topic;
    for (const rosbag::ConnectionInfo* c : view.getConnections()) {
      BagTopic& t = by_topic[c->topic];
      t.topic = c->topic;
      t.type = c->datatype;
    }
    // Message counts and time spans from the index (no message is read).
    for (auto& [name, t] : by_topic) {
      rosbag::View one(impl_->bag, rosbag::TopicQuery(name));
      t.messages = one.size();
      if (t.messages > 0) {
        t.first_time = ros_time_seconds(one.getBeginTime());
        t.last_time = ros_time_seconds(one.getEndTime());
      }
      impl_->topics.push_back(t);
    }
  } catch (const rosbag::BagException& e) {
    throw std::runtime_error(std::string("librosbag: ") + e.what());
  } catch (const ros::Exception& e) {
    throw std::runtime_error(std::string("librosbag: ") + e.what());
  }
}

BagReader::~BagReader() = default;

const std::vector<BagTopic>& BagReader::topics() const { return impl_->topics; }
std::size_t BagReader::file_size() const { return impl_->size; }

void BagReader::read(const std::vector<std::string>& topics, const BagVisitor& v) const {
  if (topics.empty()) return;
  try {
    rosbag::View view(impl_->bag, rosbag::TopicQuery(topics));
    for (const rosbag::MessageInstance& m : view) {
      const std::string& type = m.getDataType();
      const double t = ros_time_seconds(m.getTime());
      const std::string& topic = m.getTopic();
      if (type == kPointCloud2Type && v.point_cloud) {
        const auto p = m.instantiate<sensor_msgs::PointCloud2>();
        MsgPointCloud2 out;
        out.header = header_from_ros(p->header);
        out.height = p->height;
        out.width = p->width;
        for (const auto& f : p->fields) out.fields.push_back({f.name, f.offset, f.datatype, f.count});
        out.is_bigendian = p->is_bigendian != 0;
        out.point_step = p->point_step;
        out.row_step = p->row_step;
        out.data = std::move(p->data);
        out.is_dense = p->is_dense != 0;
        v.point_cloud(topic, t, out);
      } else if (type == kImuType && v.imu) {
        const auto p = m.instantiate<sensor_msgs::Imu>();
        MsgImu out;
        out.header = header_from_ros(p->header);
        copy_quaternion(p->orientation, out.orientation);
        std::copy(p->orientation_covariance.begin(), p->orientation_covariance.end(),
                  out.orientation_covariance.begin());
        out.angular_velocity = {p->angular_velocity.x, p->angular_velocity.y, p->angular_velocity.z};
        out.linear_acceleration = {p->linear_acceleration.x, p->linear_acceleration.y, p->linear_acceleration.z};
        v.imu(topic, t, out);
      } else if (type == kNavSatFixType && v.nav_sat_fix) {
        const auto p = m.instantiate<sensor_msgs::NavSatFix>();
        MsgNavSatFix out;
        out.header = header_from_ros(p->header);
        out.status = p->status.status;
        out.service = p->status.service;
        out.latitude = p->latitude;
        out.longitude = p->longitude;
        out.altitude = p->altitude;
        std::copy(p->position_covariance.begin(), p->position_covariance.end(), out.position_covariance.begin());
        out.position_covariance_type = p->position_covariance_type;
        v.nav_sat_fix(topic, t, out);
      } else if (type == kQuaternionStampedType && v.quaternion) {
        const auto p = m.instantiate<geometry_msgs::QuaternionStamped>();
        MsgQuaternionStamped out;
        out.header = header_from_ros(p->header);
        copy_quaternion(p->quaternion, out.quaternion);
        v.quaternion(topic, t, out);
      } else if (type == kRangeType && v.range) {
        const auto p = m.instantiate<sensor_msgs::Range>();
        MsgRange out;
        out.header = header_from_ros(p->header);
        out.min_range = p->min_range;
        out.max_range = p->max_range;
        out.range = p->range;
        v.range(topic, t, out);
      }
    }
  } catch (const rosbag::BagException& e) {
    throw std::runtime_error(std::string("librosbag: ") + e.what());
  } catch (const ros::Exception& e) {
    throw std::runtime_error(std::string("librosbag: ") + e.what());
  }
}

struct BagWriter::Impl {
  rosbag::Bag bag;
  template <class Msg>
  void write(const std::string& topic, double t, const Msg& m) {
    try {
      bag.write(topic, bag_time_to_ros(t), m);
    } catch (const rosbag::BagException& e) {
      throw std::runtime_error(std::string("librosbag: ") + e.what());
    }
  }
};

BagWriter::BagWriter(const std::string& path) : impl_(std::make_unique<Impl>()) {
  try {
    impl_->bag.open(path, rosbag::bagmode::Write);
  } catch (const rosbag::BagException& e) {
    throw std::runtime_error(std::string("librosbag: ") + e.what());
  }
}

BagWriter::~BagWriter() {
  try {
    close();
  } catch (...) {
  }
}

void BagWriter::close() {
  if (!impl_->bag.isOpen()) return;
  try {
    impl_->bag.close();
  } catch (const rosbag::BagException& e) {
    throw std::runtime_error(std::string("librosbag: ") + e.what());
  }
}

void BagWriter::write(const std::string& topic, double t, const MsgPointCloud2& m) {
  sensor_msgs::PointCloud2 out;
  out.header = header_to_ros(m.header);
  out.height = m.height;
  out.width = m.width;
  for (const auto& f : m.fields) {
    sensor_msgs::PointField pf;
    pf.name = f.name;
    pf.offset = f.offset;
    pf.datatype = f.datatype;
    pf.count = f.count;
    out.fields.push_back(pf);
  }
  out.is_bigendian = m.is_bigendian;
  out.point_step = m.point_step;
  out.row_step = m.row_step;
  out.data = m.data;
  out.is_dense = m.is_dense;
  impl_->write(topic, t, out);
}

void BagWriter::write(const std::string& topic, double t, const MsgImu& m) {
  sensor_msgs::Imu out;
  out.header = header_to_ros(m.header);
  out.orientation = quaternion_to_ros(m.orientation);
  std::copy(m.orientation_covariance.begin(), m.orientation_covariance.end(), out.orientation_covariance.begin());
  out.angular_velocity.x = m.angular_velocity[0];
  out.angular_velocity.y = m.angular_velocity[1];
  out.angular_velocity.z = m.angular_velocity[2];
  out.linear_acceleration.x = m.linear_acceleration[0];
  out.linear_acceleration.y = m.linear_acceleration[1];
  out.linear_acceleration.z = m.linear_acceleration[2];
  impl_->write(topic, t, out);
}

void BagWriter::write(const std::string& topic, double t, const MsgNavSatFix& m) {
  sensor_msgs::NavSatFix out;
  out.header = header_to_ros(m.header);
  out.status.status = m.status;
  out.status.service = m.service;
  out.latitude = m.latitude;
  out.longitude = m.longitude;
  out.altitude = m.altitude;
  std::copy(m.position_covariance.begin(), m.position_covariance.end(), out.position_covariance.begin());
  out.position_covariance_type = m.position_covariance_type;
  impl_->write(topic, t, out);
}

void BagWriter::write(const std::string& topic, double t, const MsgQuaternionStamped& m) {
  geometry_msgs::QuaternionStamped out;
  out.header = header_to_ros(m.header);
  out.quaternion = quaternion_to_ros(m.quaternion);
  impl_->write(topic, t, out);
}

void BagWriter::write(const std::string& topic, double t, const MsgRange& m) {
  sensor_msgs::Range out;
  out.header = header_to_ros(m.header);
  out.min_range = m.min_range;
  out.max_range = m.max_range;
  out.range = m.range;
  impl_->write(topic, t, out);
}

}  // namespace georeg::bag
