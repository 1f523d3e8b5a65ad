#include "georeg/bag/import_bag.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <deque>
#include <map>
#include <stdexcept>

#include "georeg/common/error.h"
#include "georeg/common/log.h"
#include "georeg/geo/converter.h"

namespace georeg::bag {
namespace {

const char* const kRoleNames[] = {"lidar", "imu", "gnss", "attitude", "height"};

const char* role_type(const std::string& role) {
  if (role == "lidar") return kPointCloud2Type;
  if (role == "imu") return kImuType;
  if (role == "gnss") return kNavSatFixType;
  if (role == "attitude") return kQuaternionStampedType;
  return kRangeType;
}

const std::string& configured_topic(const BagTopicsConfig& t, const std::string& role) {
  if (role == "lidar") return t.lidar;
  if (role == "imu") return t.imu;
  if (role == "gnss") return t.gnss;
  if (role == "attitude") return t.attitude;
  return t.height;
}

std::string topic_list_text(const std::vector<BagTopic>& topics) {
  std::string s;
  for (const auto& t : topics) s += (s.empty() ? "" : ", ") + t.topic + " (" + t.type + ")";
  return s.empty() ? "none" : s;
}

RoleChoice choose_topic(const std::string& path, const std::vector<BagTopic>& topics, const std::string& role,
                        const std::string& configured, std::vector<std::string>& notes) {
  const std::string type = role_type(role);
  RoleChoice c{role, "", ""};
  if (!configured.empty()) {
    const auto it = std::find_if(topics.begin(), topics.end(), [&](const BagTopic& t) { return t.topic == configured; });
    const std::string field = InputError::field("bag.topics." + role);
    if (it == topics.end())
      throw InputError(path, field, "topic " + configured + " is not in the bag (topics: " + topic_list_text(topics) + ")");
    if (it->type != type)
      throw InputError(path, field, "topic " + configured + " carries " + it->type + ", expected " + type);
    if (it->messages == 0) throw InputError(path, field, "topic " + configured + " has no messages");
    c.topic = configured;
    c.reason = "configured";
    return c;
  }
  std::vector<const BagTopic*> candidates;
  for (const auto& t : topics)
    if (t.type == type) {
      if (t.messages == 0)
        notes.push_back("topic " + t.topic + " (" + type + ") has no messages; not used");
      else
        candidates.push_back(&t);
    }
  if (candidates.empty()) return c;
  const BagTopic* best = *std::max_element(candidates.begin(), candidates.end(),
                                           [](const BagTopic* a, const BagTopic* b) { return a->messages < b->messages; });
  c.topic = best->topic;
  c.reason = candidates.size() == 1 ? "only " + type + " topic"
                                    : "most messages of " + std::to_string(candidates.size()) + " " + type +
                                          " topics (set bag.topics." + role + " to choose)";
  return c;
}

/// The time of a message under the configured clock.
double message_time(const BagConfig& c, double bag_time, const MsgHeader& h) {
  return c.stamp_source == StampSource::kBag ? bag_time : h.stamp;
}

/// A time-stamped stream (IMU, GNSS, attitude): kept in arrival order, then
/// sorted and de-duplicated. Counts go to the stats.
template <class Sample>
struct ImportStream {
  std::vector<Sample> samples;
  double last_arrival = -std::numeric_limits<double>::infinity();
  void add(const Sample& s, ImportStats& stats) {
    if (s.t < last_arrival) ++stats.out_of_order;
    last_arrival = std::max(last_arrival, s.t);
    samples.push_back(s);
  }
  std::vector<Sample> finish(double tolerance, ImportStats& stats) {
    std::stable_sort(samples.begin(), samples.end(), [](const Sample& a, const Sample& b) { return a.t < b.t; });
    std::vector<Sample> out;
    out.reserve(samples.size());
    for (const auto& s : samples) {
      if (!out.empty() && s.t - out.back().t <= tolerance) {
        ++stats.duplicates;
        continue;
      }
      out.push_back(s);
    }
    return out;
  }
};

double median_period(std::vector<double> stamps) {
  if (stamps.size() < 2) return 0.0;
  std::vector<double> d;
  for (std::size_t i = 1; i < stamps.size(); ++i) d.push_back(stamps[i] - stamps[i - 1]);
  std::nth_element(d.begin(), d.begin() + std::ptrdiff_t(d.size() / 2), d.end());
  return d[d.size() / 2];
}

/// Unit quaternions pass unchanged (bit-exact round trips); others are normalised.
Eigen::Quaterniond unit_quaternion(const Eigen::Quaterniond& q) {
  constexpr double kUnitTolerance = 1e-9;
  return std::abs(q.norm() - 1.0) <= kUnitTolerance ? q : q.normalized();
}

std::string rate_text(const BagTopic& t) {
  if (t.messages < 2 || t.last_time <= t.first_time) return "-";
  char b[32];
  std::snprintf(b, sizeof b, "%.1f Hz", double(t.messages - 1) / (t.last_time - t.first_time));
  return b;
}

}  // namespace

const RoleChoice& BagInspection::role(const std::string& name) const {
  for (const auto& r : roles)
    if (r.role == name) return r;
  throw std::out_of_range("no bag role " + name);
}

std::string utm_crs_for(double lat_deg, double lon_deg) {
  const int zone = std::clamp(int(std::floor((lon_deg + 180.0) / 6.0)) + 1, 1, 60);
  // ETRS89 / UTM zones 28-38 (EPSG:25828-25838) cover Europe.
  constexpr double kEuropeMinLat = 34.0, kEuropeMaxLat = 72.0;
  if (zone >= 28 && zone <= 38 && lat_deg >= kEuropeMinLat && lat_deg <= kEuropeMaxLat)
    return "EPSG:258" + std::to_string(zone);
  return (lat_deg >= 0.0 ? "EPSG:326" : "EPSG:327") + std::string(zone < 10 ? "0" : "") + std::to_string(zone);
}

namespace {

/// Opens the bag; a librosbag error becomes an InputError naming it.
std::unique_ptr<BagReader> open_bag(const std::string& path) {
  try {
    return std::make_unique<BagReader>(path);
  } catch (const std::runtime_error& e) {
    throw InputError(path, "", std::string("cannot read it as a ROS1 bag (") + e.what() +
                                   "); a truncated or unindexed bag can be repaired with `rosbag reindex`");
  }
}

/// inspect_bag on a bag already opened (import reads the same reader on).
BagInspection inspect_opened_bag(const BagReader& reader, const std::string& path, const BagConfig& config) {
  BagInspection out;
  out.path = path;
  out.file_size = reader.file_size();
  out.topics = reader.topics();
  for (const char* role : kRoleNames)
    out.roles.push_back(choose_topic(path, out.topics, role, configured_topic(config.topics, role), out.notes));
  if (out.role("lidar").topic.empty())
    throw InputError(path, InputError::field("bag.topics.lidar"),
                     "no sensor_msgs/PointCloud2 topic with messages (topics: " + topic_list_text(out.topics) + ")");
  const bool has_topic = !out.role("attitude").topic.empty();
  const bool has_imu = !out.role("imu").topic.empty();
  if (config.attitude_source == AttitudeSource::kTopic && !has_topic)
    throw InputError(path, InputError::field("bag.attitude_source"),
                     "'topic' needs a geometry_msgs/QuaternionStamped topic; the bag has none");
  if (config.attitude_source == AttitudeSource::kImu && !has_imu)
    throw InputError(path, InputError::field("bag.attitude_source"), "'imu' needs a sensor_msgs/Imu topic; none");
  out.attitude_from_imu = has_imu && (config.attitude_source == AttitudeSource::kImu ||
                                      (config.attitude_source == AttitudeSource::kAuto && !has_topic));
  if (config.attitude_source == AttitudeSource::kImu || config.attitude_source == AttitudeSource::kNone)
    for (auto& r : out.roles)
      if (r.role == "attitude" && !r.topic.empty()) {
        out.notes.push_back("attitude topic " + r.topic + " not used (bag.attitude_source)");
        r.topic.clear();
        r.reason = "not used";
      }
  if (!out.role("height").topic.empty())
    out.notes.push_back("height topic " + out.role("height").topic + " found; the pipeline does not use it");
  for (const auto& t : out.topics) {
    bool used = false;
    for (const auto& r : out.roles) used |= r.topic == t.topic;
    const bool known = t.type == kPointCloud2Type || t.type == kImuType || t.type == kNavSatFixType ||
                       t.type == kQuaternionStampedType || t.type == kRangeType;
    if (!used && t.messages > 0)
      out.notes.push_back("topic " + t.topic + " (" + t.type + ") not used" +
                          (known ? "" : ": georeg does not read this message type"));
  }
  return out;
}

}  // namespace

BagInspection inspect_bag(const std::string& path, const BagConfig& config) {
  return inspect_opened_bag(*open_bag(path), path, config);
}

std::string bag_info_text(const BagInspection& b) {
  std::string s;
  char line[512];
  std::snprintf(line, sizeof line, "bag %s (%.1f MB)\n", b.path.c_str(), double(b.file_size) / 1e6);
  s += line;
  std::snprintf(line, sizeof line, "  %-32s %-34s %9s %10s %12s\n", "topic", "type", "messages", "rate", "span [s]");
  s += line;
  for (const auto& t : b.topics) {
    std::snprintf(line, sizeof line, "  %-32s %-34s %9zu %10s %12.1f\n", t.topic.c_str(), t.type.c_str(), t.messages,
                  rate_text(t).c_str(), t.messages > 0 ? t.last_time - t.first_time : 0.0);
    s += line;
  }
  s += "uses\n";
  for (const auto& r : b.roles) {
    std::string what = r.topic.empty() ? "-" : r.topic + "  (" + r.reason + ")";
    if (r.role == "attitude" && r.topic.empty() && b.attitude_from_imu)
      what = "orientation of the Imu messages on " + b.role("imu").topic;
    std::snprintf(line, sizeof line, "  %-9s %s\n", r.role.c_str(), what.c_str());
    s += line;
  }
  for (const auto& n : b.notes) s += "note: " + n + "\n";
  return s;
}

std::string import_stats_text(const ImportStats& s) {
  char b[1024];
  std::snprintf(b, sizeof b,
                "imported %zu scans (%zu points), %zu IMU samples, %zu GNSS fixes (%zu without fix), %zu attitude "
                "samples into a dataset in %s\n"
                "  dropped: %zu non-finite points, %zu no-return (0,0,0) points, %zu empty scans, %zu duplicate "
                "messages, %zu scans beyond the reorder window; %zu messages arrived out of order (sorted in); "
                "%zu scans timed from the azimuth\n"
                "  %.1f MB in %.2f s (%.1f MB/s)\n",
                s.scans, s.points, s.imu, s.gnss, s.gnss_no_fix, s.attitude, s.crs.c_str(),
                s.dropped_non_finite_points, s.dropped_no_return_points, s.empty_scans, s.duplicates, s.late_scans,
                s.out_of_order, s.scans_time_from_azimuth, double(s.bytes) / 1e6, s.seconds,
                s.seconds > 0 ? double(s.bytes) / 1e6 / s.seconds : 0.0);
  return b;
}

ImportStats import_bag(const std::string& path, const std::string& out_dir, const BagConfig& config,
                       const std::optional<io::DatasetInfo>& given_info, bool quiet) {
  const Stopwatch clock;
  const std::unique_ptr<BagReader> opened = open_bag(path);
  const BagReader& reader = *opened;
  const BagInspection insp = inspect_opened_bag(reader, path, config);
  ImportStats stats;
  stats.bytes = insp.file_size;

  io::DatasetInfo info = given_info.value_or(io::DatasetInfo{});
  io::DatasetWriter writer(out_dir, info);

  std::vector<std::string> topics;
  std::size_t total = 0;
  for (const auto& r : insp.roles)
    if (!r.topic.empty() && r.role != "height") {
      topics.push_back(r.topic);
      for (const auto& t : insp.topics)
        if (t.topic == r.topic) total += t.messages;
    }
  Progress progress("bag", total, quiet);
  std::size_t done = 0;

  ImportStream<sensors::ImuSample> imu;
  ImportStream<sensors::GnssFix> gnss;
  ImportStream<sensors::AttitudeSample> attitude;
  std::size_t imu_without_orientation = 0, invalid_attitude = 0, invalid_gnss = 0, max_ring = 0;
  bool any_ring = false;

  // Point clouds: a small window sorted by stamp; the oldest is written when
  // the window is full (and all at the end).
  std::deque<DecodedCloud> window;
  std::vector<double> scan_stamps;
  double last_written = -std::numeric_limits<double>::infinity(), last_arrival = last_written;
  std::size_t message_index = 0;
  auto write_oldest = [&] {
    DecodedCloud& d = window.front();
    if (d.stamp <= last_written + config.duplicate_tolerance_s) {
      ++(d.stamp + config.duplicate_tolerance_s >= last_written ? stats.duplicates : stats.late_scans);
    } else {
      sensors::Scan scan;
      scan.index = stats.scans;
      scan.stamp = d.stamp;
      scan.cloud = std::move(d.cloud);
      writer.append_scan(scan);
      scan_stamps.push_back(scan.stamp);
      last_written = scan.stamp;
      ++stats.scans;
      stats.points += scan.cloud.size();
    }
    window.pop_front();
  };

  BagVisitor v;
  const std::string& lidar_topic = insp.role("lidar").topic;
  v.point_cloud = [&](const std::string& topic, double t_bag, const MsgPointCloud2& m) {
    progress.update(++done);
    if (topic != lidar_topic) return;
    const std::string where = "topic " + topic + ", message " + std::to_string(message_index++);
    DecodedCloud d = decode_point_cloud2(m, config.point_cloud, path, where);
    if (config.stamp_source == StampSource::kBag) d.stamp += t_bag - m.header.stamp;
    stats.dropped_non_finite_points += d.dropped_non_finite;
    stats.dropped_no_return_points += d.dropped_no_return;
    stats.scans_time_from_azimuth += d.time_from_azimuth ? 1 : 0;
    if (d.cloud.empty()) {
      ++stats.empty_scans;
      return;
    }
    for (const auto r : d.cloud.ring) max_ring = std::max<std::size_t>(max_ring, r);
    any_ring |= d.cloud.has_ring();
    if (d.stamp < last_arrival) ++stats.out_of_order;
    last_arrival = std::max(last_arrival, d.stamp);
    const auto pos = std::upper_bound(window.begin(), window.end(), d.stamp,
                                      [](double s, const DecodedCloud& c) { return s < c.stamp; });
    window.insert(pos, std::move(d));
    if (window.size() > config.reorder_window) write_oldest();
  };
  v.imu = [&](const std::string&, double t_bag, const MsgImu& m) {
    progress.update(++done);
    const double t = message_time(config, t_bag, m.header);
    sensors::ImuSample s;
    s.t = t;
    s.gyro = Eigen::Vector3d(m.angular_velocity[0], m.angular_velocity[1], m.angular_velocity[2]);
    s.accel = Eigen::Vector3d(m.linear_acceleration[0], m.linear_acceleration[1], m.linear_acceleration[2]);
    if (s.gyro.allFinite() && s.accel.allFinite() && std::isfinite(t)) imu.add(s, stats);
    if (!insp.attitude_from_imu) return;
    // orientation_covariance[0] = -1: the driver has no orientation (sensor_msgs/Imu).
    const Eigen::Quaterniond q(m.orientation[3], m.orientation[0], m.orientation[1], m.orientation[2]);
    if (m.orientation_covariance[0] == -1.0 || !q.coeffs().allFinite() || q.norm() < 0.5) {
      ++imu_without_orientation;
      return;
    }
    attitude.add(sensors::AttitudeSample{t, unit_quaternion(q)}, stats);
  };
  v.quaternion = [&](const std::string&, double t_bag, const MsgQuaternionStamped& m) {
    progress.update(++done);
    const Eigen::Quaterniond q(m.quaternion[3], m.quaternion[0], m.quaternion[1], m.quaternion[2]);
    if (!q.coeffs().allFinite() || q.norm() < 0.5) {
      ++invalid_attitude;
      return;
    }
    attitude.add(sensors::AttitudeSample{message_time(config, t_bag, m.header), unit_quaternion(q)}, stats);
  };
  v.nav_sat_fix = [&](const std::string& topic, double t_bag, const MsgNavSatFix& m) {
    progress.update(++done);
    sensors::GnssFix f;
    f.t = message_time(config, t_bag, m.header);
    if (m.status < -1 || m.status > 2)
      throw InputError(path, "topic " + topic + ", stamp " + std::to_string(f.t),
                       "NavSatStatus " + std::to_string(int(m.status)) + " (expected -1, 0, 1 or 2)");
    f.status = static_cast<sensors::GnssStatus>(m.status);
    f.lat_deg = m.latitude;
    f.lon_deg = m.longitude;
    f.alt_m = m.altitude;
    // COVARIANCE_TYPE_UNKNOWN (0): the configured sigma stands in.
    const double unknown = config.gnss_sigma_if_unknown_m * config.gnss_sigma_if_unknown_m;
    f.cov_m2 = m.position_covariance_type == 0
                   ? Eigen::Vector3d::Constant(unknown)
                   : Eigen::Vector3d(m.position_covariance[0], m.position_covariance[4], m.position_covariance[8]);
    if (f.status == sensors::GnssStatus::kNoFix) {
      ++stats.gnss_no_fix;
      return;  // no position: not a fix the pipeline can use
    }
    if (!std::isfinite(f.lat_deg) || !std::isfinite(f.lon_deg) || !std::isfinite(f.alt_m) || !f.cov_m2.allFinite() ||
        (f.cov_m2.array() < 0.0).any()) {
      ++invalid_gnss;
      return;
    }
    gnss.add(f, stats);
  };
  try {
    reader.read(topics, v);
  } catch (const std::runtime_error& e) {
    if (dynamic_cast<const InputError*>(&e) != nullptr) throw;
    throw InputError(path, "message " + std::to_string(done), std::string("cannot read the bag: ") + e.what());
  }
  while (!window.empty()) write_oldest();
  progress.finish();

  const auto imu_samples = imu.finish(config.duplicate_tolerance_s, stats);
  const auto gnss_fixes = gnss.finish(config.duplicate_tolerance_s, stats);
  const auto att_samples = attitude.finish(config.duplicate_tolerance_s, stats);
  writer.write_imu(imu_samples);
  writer.write_gnss(gnss_fixes);
  writer.write_attitude(att_samples);
  stats.imu = imu_samples.size();
  stats.gnss = gnss_fixes.size();
  stats.attitude = att_samples.size();
  if (imu_without_orientation > 0)
    spdlog::warn("bag {}: {} Imu messages without an orientation (no attitude from them)", path, imu_without_orientation);
  if (invalid_attitude > 0) spdlog::warn("bag {}: {} attitude quaternions not finite or zero (dropped)", path, invalid_attitude);
  if (invalid_gnss > 0) spdlog::warn("bag {}: {} NavSatFix with non-finite or negative values (dropped)", path, invalid_gnss);

  if (!given_info) {
    // No dataset.yaml: what can be measured is measured, the rest is said.
    if (!gnss_fixes.empty()) {
      info.crs = utm_crs_for(gnss_fixes.front().lat_deg, gnss_fixes.front().lon_deg);
      const geo::GeoConverter conv(info.crs);
      const Eigen::Vector3d w = conv.to_world(gnss_fixes.front().lat_deg, gnss_fixes.front().lon_deg,
                                              gnss_fixes.front().alt_m);
      info.origin = (w / config.origin_rounding_m).array().round() * config.origin_rounding_m;
    } else {
      spdlog::warn("bag {}: no GNSS fix; dataset CRS {} and origin (0, 0, 0) are placeholders", path, info.crs);
    }
    const double scan_period = median_period(scan_stamps);
    if (scan_period > 0) info.lidar.rate_hz = 1.0 / scan_period;
    if (any_ring) info.lidar.rings = int(max_ring) + 1;
    std::vector<double> t;
    for (const auto& s : imu_samples) t.push_back(s.t);
    if (const double p = median_period(t); p > 0) info.imu.rate_hz = 1.0 / p;
    t.clear();
    for (const auto& s : gnss_fixes) t.push_back(s.t);
    if (const double p = median_period(t); p > 0) info.gnss.rate_hz = 1.0 / p;
    t.clear();
    for (const auto& s : att_samples) t.push_back(s.t);
    if (const double p = median_period(t); p > 0) info.attitude.rate_hz = 1.0 / p;
    info.description = "imported from the ROS1 bag " + path;
    spdlog::warn("bag {}: no dataset.yaml given: LiDAR extrinsic T_body_lidar and GNSS lever arm are identity/zero; "
              "pass --info with the sensor setup for a real flight",
              path);
    writer.write_info(info);
  }
  writer.close();
  stats.crs = info.crs;
  stats.seconds = clock.seconds();
  return stats;
}

}  // namespace georeg::bag
