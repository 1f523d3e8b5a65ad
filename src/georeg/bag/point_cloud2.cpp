#include "georeg/bag/point_cloud2.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numbers>
#include <optional>
#include <sstream>
#include <vector>

#include "georeg/common/error.h"

namespace georeg::bag {
namespace {

// sensor_msgs/PointField datatypes.
enum PointFieldType : std::uint8_t {
  kInt8 = 1, kUint8 = 2, kInt16 = 3, kUint16 = 4, kInt32 = 5, kUint32 = 6, kFloat32 = 7, kFloat64 = 8
};

std::size_t pc2_type_size(std::uint8_t t) {
  switch (t) {
    case kInt8: case kUint8: return 1;
    case kInt16: case kUint16: return 2;
    case kInt32: case kUint32: case kFloat32: return 4;
    case kFloat64: return 8;
    default: return 0;
  }
}

bool pc2_is_integer(std::uint8_t t) { return t != kFloat32 && t != kFloat64; }

/// A field of the layout, checked against point_step.
struct Pc2Field {
  std::size_t offset = 0;
  std::uint8_t type = 0;
};

/// Reads field f of the point at p as double, swapping bytes for big-endian data.
double pc2_read(const std::uint8_t* p, const Pc2Field& f, bool big_endian) {
  std::uint8_t b[8];
  const std::size_t n = pc2_type_size(f.type);
  std::memcpy(b, p + f.offset, n);
  if (big_endian) std::reverse(b, b + n);
  switch (f.type) {
    case kInt8: { std::int8_t v; std::memcpy(&v, b, 1); return v; }
    case kUint8: return b[0];
    case kInt16: { std::int16_t v; std::memcpy(&v, b, 2); return v; }
    case kUint16: { std::uint16_t v; std::memcpy(&v, b, 2); return v; }
    case kInt32: { std::int32_t v; std::memcpy(&v, b, 4); return v; }
    case kUint32: { std::uint32_t v; std::memcpy(&v, b, 4); return v; }
    case kFloat32: { float v; std::memcpy(&v, b, 4); return v; }
    default: { double v; std::memcpy(&v, b, 8); return v; }
  }
}

std::vector<std::string> pc2_split_names(const std::string& list) {
  std::vector<std::string> out;
  std::stringstream s(list);
  std::string name;
  while (std::getline(s, name, ','))
    if (!name.empty()) out.push_back(name);
  return out;
}

std::string pc2_layout_text(const MsgPointCloud2& m) {
  std::string s;
  for (const auto& f : m.fields) s += (s.empty() ? "" : " ") + f.name;
  return s.empty() ? "(no fields)" : s;
}

/// The first field of `names` present in the message, checked.
std::optional<Pc2Field> pc2_find(const MsgPointCloud2& m, const std::vector<std::string>& names,
                                 const std::string& source, const std::string& where) {
  for (const auto& name : names)
    for (const auto& f : m.fields) {
      if (f.name != name) continue;
      const std::size_t size = pc2_type_size(f.datatype);
      if (size == 0)
        throw InputError(source, where + ", field '" + f.name + "'",
                         "unknown PointField datatype " + std::to_string(f.datatype) + " (expected 1..8)");
      if (f.offset + size > m.point_step)
        throw InputError(source, where + ", field '" + f.name + "'",
                         "offset " + std::to_string(f.offset) + " + " + std::to_string(size) +
                             " bytes lies beyond point_step " + std::to_string(m.point_step));
      return Pc2Field{f.offset, f.datatype};
    }
  return std::nullopt;
}

}  // namespace

DecodedCloud decode_point_cloud2(const MsgPointCloud2& m, const PointCloud2Config& c, const std::string& source,
                                 const std::string& where) {
  const auto x = pc2_find(m, {"x"}, source, where), y = pc2_find(m, {"y"}, source, where),
             z = pc2_find(m, {"z"}, source, where);
  if (!x || !y || !z)
    throw InputError(source, where, "PointCloud2 without x, y and z fields (fields: " + pc2_layout_text(m) + ")");
  const std::size_t n = std::size_t(m.width) * m.height;
  if (n > 0 && (m.point_step == 0 || m.row_step < std::size_t(m.width) * m.point_step ||
                m.data.size() < std::size_t(m.height) * m.row_step))
    throw InputError(source, where,
                     "PointCloud2 data of " + std::to_string(m.data.size()) + " bytes is shorter than height " +
                         std::to_string(m.height) + " x row_step " + std::to_string(m.row_step) + " (width " +
                         std::to_string(m.width) + " x point_step " + std::to_string(m.point_step) + ")");
  const auto time = pc2_find(m, pc2_split_names(c.time_fields), source, where);
  const auto ring = pc2_find(m, pc2_split_names(c.ring_fields), source, where);
  const auto intensity = pc2_find(m, pc2_split_names(c.intensity_fields), source, where);
  const auto label = pc2_find(m, {c.label_field}, source, where);
  if (!time && c.missing_time == MissingPointTime::kError)
    throw InputError(source, where,
                     "PointCloud2 without a per-point time field (looked for " + c.time_fields + "; fields: " +
                         pc2_layout_text(m) + "); set bag.point_cloud.missing_time: azimuth for a constant-rate "
                         "time from the azimuth, or name the field in bag.point_cloud.time_fields");
  const double time_scale = time && pc2_is_integer(time->type) ? 1e-9 : 1.0;

  DecodedCloud out;
  out.time_from_azimuth = !time;
  sensors::PointCloud& cloud = out.cloud;
  cloud.reserve(n);
  std::vector<double> t_abs;  // per kept point, seconds after the header stamp
  t_abs.reserve(n);
  if (ring) cloud.ring.reserve(n);
  if (intensity) cloud.intensity.reserve(n);
  if (label) cloud.label.reserve(n);
  for (std::uint32_t row = 0; row < m.height; ++row)
    for (std::uint32_t col = 0; col < m.width; ++col) {
      const std::uint8_t* p = m.data.data() + std::size_t(row) * m.row_step + std::size_t(col) * m.point_step;
      const double px = pc2_read(p, *x, m.is_bigendian), py = pc2_read(p, *y, m.is_bigendian),
                   pz = pc2_read(p, *z, m.is_bigendian);
      if (!std::isfinite(px) || !std::isfinite(py) || !std::isfinite(pz)) {
        ++out.dropped_non_finite;
        continue;
      }
      if (px == 0.0 && py == 0.0 && pz == 0.0) {
        ++out.dropped_no_return;
        continue;
      }
      double t = 0.0;
      if (time) {
        t = pc2_read(p, *time, m.is_bigendian) * time_scale;
        if (c.point_time == PointTime::kAbsolute) t -= m.header.stamp;
        if (!std::isfinite(t)) {
          ++out.dropped_non_finite;
          continue;
        }
      }
      cloud.xyz.emplace_back(float(px), float(py), float(pz));
      t_abs.push_back(t);
      if (ring) cloud.ring.push_back(static_cast<std::uint16_t>(pc2_read(p, *ring, m.is_bigendian)));
      if (intensity) cloud.intensity.push_back(static_cast<float>(pc2_read(p, *intensity, m.is_bigendian)));
      if (label) cloud.label.push_back(static_cast<std::uint8_t>(pc2_read(p, *label, m.is_bigendian)));
    }
  if (!time && !cloud.empty()) {
    // Constant rotation rate: time is the azimuth swept since the first point.
    const double two_pi = 2.0 * std::numbers::pi;
    const double sign = c.rotation == Rotation::kClockwise ? 1.0 : -1.0;
    const double a0 = std::atan2(cloud.xyz[0].y(), cloud.xyz[0].x());
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      double swept = sign * (a0 - std::atan2(cloud.xyz[i].y(), cloud.xyz[i].x()));
      swept = std::fmod(swept + 2.0 * two_pi, two_pi);
      t_abs[i] = swept / two_pi * c.scan_period_s;
    }
  }
  // The stamp moves back to the earliest point if one lies before the header.
  double t_min = 0.0;
  for (const double t : t_abs) t_min = std::min(t_min, t);
  out.stamp = m.header.stamp + t_min;
  cloud.time_s.resize(t_abs.size());
  for (std::size_t i = 0; i < t_abs.size(); ++i) cloud.time_s[i] = static_cast<float>(t_abs[i] - t_min);
  return out;
}

MsgPointCloud2 encode_ouster_point_cloud2(const sensors::PointCloud& cloud, const MsgHeader& header) {
  // Offsets of the Ouster ROS driver's point (PCL-aligned x y z, then the rest).
  struct OusterField {
    const char* name;
    std::uint32_t offset;
    std::uint8_t type;
  };
  static constexpr OusterField kFields[] = {
      {"x", 0, kFloat32},       {"y", 4, kFloat32},  {"z", 8, kFloat32},        {"intensity", 16, kFloat32},
      {"t", 20, kUint32},       {"reflectivity", 24, kUint16}, {"ring", 26, kUint16}, {"ambient", 28, kUint16},
      {"range", 32, kUint32}};
  constexpr std::uint32_t kLabelOffset = 36;
  constexpr std::uint32_t kPointStep = 48;
  MsgPointCloud2 m;
  m.header = header;
  m.height = 1;
  m.width = static_cast<std::uint32_t>(cloud.size());
  for (const auto& f : kFields) m.fields.push_back({f.name, f.offset, f.type, 1});
  if (cloud.has_label()) m.fields.push_back({"label", kLabelOffset, kUint8, 1});
  m.point_step = kPointStep;
  m.row_step = kPointStep * m.width;
  m.is_dense = true;
  m.data.assign(std::size_t(m.row_step), 0);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    std::uint8_t* p = m.data.data() + i * kPointStep;
    const Eigen::Vector3f& q = cloud.xyz[i];
    std::memcpy(p + 0, &q.x(), 4);
    std::memcpy(p + 4, &q.y(), 4);
    std::memcpy(p + 8, &q.z(), 4);
    const float in = cloud.has_intensity() ? cloud.intensity[i] : 0.0f;
    std::memcpy(p + 16, &in, 4);
    const double t_ns = cloud.has_time() ? std::round(double(cloud.time_s[i]) * 1e9) : 0.0;
    const auto t = static_cast<std::uint32_t>(std::clamp(t_ns, 0.0, double(std::numeric_limits<std::uint32_t>::max())));
    std::memcpy(p + 20, &t, 4);
    const std::uint16_t ring = cloud.has_ring() ? cloud.ring[i] : 0;
    std::memcpy(p + 26, &ring, 2);
    const auto range_mm = static_cast<std::uint32_t>(std::lround(q.norm() * 1000.0f));
    std::memcpy(p + 32, &range_mm, 4);
    if (cloud.has_label()) p[kLabelOffset] = cloud.label[i];
  }
  return m;
}

}  // namespace georeg::bag
