// A dataset folder written as a ROS1 bag (`georeg simulate --bag`, issue 9
// item 2): the same flight through the bag reader as through the folder.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "georeg/bag/import_bag.h"
#include "georeg/bag/point_cloud2.h"
#include "georeg/common/error.h"
#include "georeg/common/log.h"

namespace georeg::bag {
namespace {

// The bag's queries start at 1 ns (ros::TIME_MIN): a message at 0 would be unseen.
double write_bag_time(double t) { return std::max(t, 1e-9); }

MsgHeader write_bag_header(double t, const char* frame, std::uint32_t seq) {
  MsgHeader h;
  h.stamp = t;
  h.frame_id = frame;
  h.seq = seq;
  return h;
}

}  // namespace

std::size_t write_dataset_bag(const io::Dataset& ds, const std::string& path, const BagWriteTopics& topics,
                              bool quiet) {
  if (!ds.scans.empty() && ds.scans.front().stamp < 0.0)
    throw InputError(ds.dir, "scans.csv", "a ROS bag cannot hold negative stamps (first scan at " +
                                              std::to_string(ds.scans.front().stamp) + " s)");
  try {
    BagWriter w(path);
    std::size_t i_imu = 0, i_gnss = 0, i_att = 0;
    // IMU, GNSS and attitude up to time t, in time order, before the scan at t.
    auto flush_until = [&](double t) {
      while (true) {
        const double t_imu = i_imu < ds.imu.size() ? ds.imu[i_imu].t : INFINITY;
        const double t_gnss = i_gnss < ds.gnss.size() ? ds.gnss[i_gnss].t : INFINITY;
        const double t_att = i_att < ds.attitude.size() ? ds.attitude[i_att].t : INFINITY;
        const double t_next = std::min({t_imu, t_gnss, t_att});
        if (std::isinf(t_next) || t_next > t) return;
        if (t_next == t_imu) {
          const auto& s = ds.imu[i_imu];
          MsgImu m;
          m.header = write_bag_header(s.t, "body", std::uint32_t(i_imu++));
          m.orientation_covariance[0] = -1.0;  // no orientation in this message
          m.angular_velocity = {s.gyro.x(), s.gyro.y(), s.gyro.z()};
          m.linear_acceleration = {s.accel.x(), s.accel.y(), s.accel.z()};
          w.write(topics.imu, write_bag_time(s.t), m);
        } else if (t_next == t_gnss) {
          const auto& f = ds.gnss[i_gnss];
          MsgNavSatFix m;
          m.header = write_bag_header(f.t, "gnss", std::uint32_t(i_gnss++));
          m.status = static_cast<std::int8_t>(f.status);
          m.latitude = f.lat_deg;
          m.longitude = f.lon_deg;
          m.altitude = f.alt_m;
          m.position_covariance[0] = f.cov_m2.x();
          m.position_covariance[4] = f.cov_m2.y();
          m.position_covariance[8] = f.cov_m2.z();
          m.position_covariance_type = 2;  // COVARIANCE_TYPE_DIAGONAL_KNOWN
          w.write(topics.gnss, write_bag_time(f.t), m);
        } else {
          const auto& a = ds.attitude[i_att];
          MsgQuaternionStamped m;
          m.header = write_bag_header(a.t, "body", std::uint32_t(i_att++));
          m.quaternion = {a.q_enu_body.x(), a.q_enu_body.y(), a.q_enu_body.z(), a.q_enu_body.w()};
          w.write(topics.attitude, write_bag_time(a.t), m);
        }
      }
    };
    Progress progress("bag", ds.num_scans(), quiet);
    for (std::size_t i = 0; i < ds.num_scans(); ++i) {
      const sensors::Scan scan = ds.load_scan(i);
      flush_until(scan.stamp);
      const MsgPointCloud2 m = encode_ouster_point_cloud2(scan.cloud, write_bag_header(scan.stamp, "os_sensor",
                                                                                       std::uint32_t(i)));
      w.write(topics.lidar, write_bag_time(scan.stamp), m);
      progress.update(i + 1);
    }
    flush_until(INFINITY);
    progress.finish();
    w.close();
  } catch (const std::runtime_error& e) {
    if (dynamic_cast<const InputError*>(&e) != nullptr) throw;
    throw InputError(path, "", std::string("cannot write the bag: ") + e.what());
  }
  return static_cast<std::size_t>(std::filesystem::file_size(path));
}

}  // namespace georeg::bag
