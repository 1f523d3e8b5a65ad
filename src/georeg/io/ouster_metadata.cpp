#include "georeg/io/ouster_metadata.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <sstream>

#include "georeg/common/error.h"

namespace georeg::io {
namespace {

using OusterJson = nlohmann::json;

// Where each field lives: the section of the nested layout ("" = top level of
// the legacy layout).
struct OusterMetaReader {
  const OusterJson& root;
  const std::string& source;
  bool nested;

  const OusterJson& section(const char* name) const {
    if (!nested) return root;
    auto it = root.find(name);
    if (it == root.end() || !it->is_object())
      throw InputError(source, InputError::field(name), "expected an object (nested metadata layout)");
    return *it;
  }
  const OusterJson& get(const char* sec, const char* key) const {
    const OusterJson& s = section(sec);
    auto it = s.find(key);
    if (it == s.end()) throw InputError(source, InputError::field(key), "missing");
    return *it;
  }
  bool has(const char* sec, const char* key) const {
    if (nested && !root.contains(sec)) return false;
    return section(sec).contains(key);
  }
  double number(const char* sec, const char* key) const {
    const OusterJson& v = get(sec, key);
    if (!v.is_number() || !std::isfinite(v.get<double>()))
      throw InputError(source, InputError::field(key), "expected a finite number");
    return v.get<double>();
  }
  int integer(const char* sec, const char* key, int lo, int hi) const {
    const OusterJson& v = get(sec, key);
    if (!v.is_number_integer() || v.get<long long>() < lo || v.get<long long>() > hi)
      throw InputError(source, InputError::field(key),
                       "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return static_cast<int>(v.get<long long>());
  }
  std::string string(const char* sec, const char* key) const {
    const OusterJson& v = get(sec, key);
    if (!v.is_string()) throw InputError(source, InputError::field(key), "expected a string");
    return v.get<std::string>();
  }
  std::vector<double> numbers(const char* sec, const char* key, std::size_t n) const {
    const OusterJson& v = get(sec, key);
    const std::string expected = "expected " + std::to_string(n) + " numbers";
    if (!v.is_array() || v.size() != n)
      throw InputError(source, InputError::field(key),
                       expected + ", got " + (v.is_array() ? std::to_string(v.size()) + " entries" : "no array"));
    std::vector<double> out;
    out.reserve(n);
    for (const auto& x : v) {
      if (!x.is_number() || !std::isfinite(x.get<double>()))
        throw InputError(source, InputError::field(key), expected + ", entry " + std::to_string(out.size()) +
                                                             " is not a finite number");
      out.push_back(x.get<double>());
    }
    return out;
  }
  Eigen::Matrix4d matrix(const char* sec, const char* key) const {
    const auto v = numbers(sec, key, 16);
    Eigen::Matrix4d m;
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) m(r, c) = v[static_cast<std::size_t>(4 * r + c)];  // row-major in the JSON
    if (m.row(3) != Eigen::RowVector4d(0, 0, 0, 1))
      throw InputError(source, InputError::field(key), "expected a homogeneous 4x4 transform (last row 0 0 0 1)");
    return m;
  }
};

OusterLidarProfile ouster_profile_from_name(const std::string& name, const std::string& source) {
  if (name == "LEGACY") return OusterLidarProfile::kLegacy;
  if (name == "RNG15_RFL8_NIR8") return OusterLidarProfile::kRng15Rfl8Nir8;
  if (name == "RNG19_RFL8_SIG16_NIR16") return OusterLidarProfile::kRng19Rfl8Sig16Nir16;
  throw InputError(source, InputError::field("udp_profile_lidar"),
                   "expected LEGACY, RNG15_RFL8_NIR8 or RNG19_RFL8_SIG16_NIR16 (the decoded profiles), got '" + name + "'");
}

// "1024x10" -> columns 1024, rate 10 Hz.
void ouster_parse_lidar_mode(const std::string& mode, const std::string& source, int& columns, double& rate) {
  const auto x = mode.find('x');
  try {
    if (x == std::string::npos) throw std::invalid_argument(mode);
    std::size_t used = 0;
    columns = std::stoi(mode.substr(0, x), &used);
    if (used != x) throw std::invalid_argument(mode);
    const std::string r = mode.substr(x + 1);
    rate = std::stod(r, &used);
    if (used != r.size() || columns <= 0 || !(rate > 0.0)) throw std::invalid_argument(mode);
  } catch (const std::exception&) {
    throw InputError(source, InputError::field("lidar_mode"),
                     "expected <columns>x<rate>, e.g. 1024x10, got '" + mode + "'");
  }
}

OusterJson ouster_parse_root(const std::string& json_text, const std::string& source) {
  OusterJson root;
  try {
    root = OusterJson::parse(json_text);
  } catch (const OusterJson::parse_error& e) {
    throw InputError(source, InputError::byte(e.byte), std::string("not valid JSON: ") + e.what());
  }
  if (!root.is_object()) throw InputError(source, "", "expected a JSON object at the top level");
  return root;
}

std::string ouster_read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open the file for reading");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// The beam tables and frames of either layout (see OusterBeamIntrinsics);
/// `beams` > 0: the tables must have that many entries (pixels_per_column).
OusterBeamIntrinsics ouster_beam_intrinsics(const OusterJson& root, const std::string& source, std::size_t beams) {
  const bool nested = root.contains("beam_intrinsics");
  const OusterMetaReader r{root, source, nested};
  OusterBeamIntrinsics b;
  if (beams == 0) {
    const auto& alt = r.get("beam_intrinsics", "beam_altitude_angles");
    if (!alt.is_array() || alt.empty())
      throw InputError(source, InputError::field("beam_altitude_angles"), "expected an array of at least one number");
    beams = alt.size();
  }
  b.beam_altitude_angles_deg = r.numbers("beam_intrinsics", "beam_altitude_angles", beams);
  b.beam_azimuth_angles_deg = r.numbers("beam_intrinsics", "beam_azimuth_angles", beams);
  for (std::size_t i = 0; i < b.beam_altitude_angles_deg.size(); ++i)
    if (std::abs(b.beam_altitude_angles_deg[i]) > 90.0)
      throw InputError(source, InputError::field("beam_altitude_angles[" + std::to_string(i) + "]"),
                       "expected an elevation within [-90, 90] degrees");
  b.lidar_origin_to_beam_origin_mm = r.number("beam_intrinsics", "lidar_origin_to_beam_origin_mm");
  if (b.lidar_origin_to_beam_origin_mm < 0.0)
    throw InputError(source, InputError::field("lidar_origin_to_beam_origin_mm"), "expected a non-negative number [mm]");
  b.lidar_to_sensor_transform = r.matrix("lidar_intrinsics", "lidar_to_sensor_transform");
  const Eigen::Matrix3d R = b.lidar_to_sensor_transform.topLeftCorner<3, 3>();
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-3 || std::abs(R.determinant() - 1.0) > 1e-3)
    throw InputError(source, InputError::field("lidar_to_sensor_transform"),
                     "expected a row-major 4x4 rigid transform (rotation + translation in mm)");
  if (r.has("sensor_info", "prod_line")) b.prod_line = r.string("sensor_info", "prod_line");
  if (r.has("config_params", "lidar_mode")) {
    b.lidar_mode = r.string("config_params", "lidar_mode");
    ouster_parse_lidar_mode(b.lidar_mode, source, b.columns, b.rate_hz);
  } else {
    const OusterJson* fmt = nested ? (root.contains("lidar_data_format") ? &root["lidar_data_format"] : nullptr)
                                   : (root.contains("data_format") ? &root["data_format"] : nullptr);
    if (fmt && fmt->is_object() && fmt->contains("columns_per_frame") && (*fmt)["columns_per_frame"].is_number_integer())
      b.columns = (*fmt)["columns_per_frame"].get<int>();
  }
  return b;
}

}  // namespace

OusterBeamIntrinsics parse_ouster_beam_intrinsics(const std::string& json_text, const std::string& source) {
  return ouster_beam_intrinsics(ouster_parse_root(json_text, source), source, 0);
}

OusterBeamIntrinsics read_ouster_beam_intrinsics(const std::string& path) {
  return parse_ouster_beam_intrinsics(ouster_read_file(path), path);
}

const char* ouster_profile_name(OusterLidarProfile p) {
  switch (p) {
    case OusterLidarProfile::kLegacy: return "LEGACY";
    case OusterLidarProfile::kRng15Rfl8Nir8: return "RNG15_RFL8_NIR8";
    case OusterLidarProfile::kRng19Rfl8Sig16Nir16: return "RNG19_RFL8_SIG16_NIR16";
  }
  return "?";
}

bool OusterDataFormat::in_window(int m) const {
  if (column_window_first <= column_window_last) return m >= column_window_first && m <= column_window_last;
  return m >= column_window_first || m <= column_window_last;  // wraps through 0
}

int OusterDataFormat::window_columns() const {
  if (column_window_first <= column_window_last) return column_window_last - column_window_first + 1;
  return columns_per_frame - column_window_first + column_window_last + 1;
}

OusterMetadata parse_ouster_metadata(const std::string& json_text, const std::string& source) {
  const OusterJson root = ouster_parse_root(json_text, source);

  const bool nested = root.contains("beam_intrinsics");
  const OusterMetaReader r{root, source, nested};
  // Section names of the nested layout; ignored by the legacy one.
  const char* kFormat = "lidar_data_format";
  const char* kConfig = "config_params";
  const char* kInfo = "sensor_info";
  const char* kImu = "imu_intrinsics";
  const char* kFormatSec = nested ? kFormat : "data_format";

  OusterMetadata m;
  m.source = source;
  if (!nested) {
    if (!root.contains("data_format") || !root["data_format"].is_object())
      throw InputError(source, InputError::field("data_format"), "expected an object");
    m.json_calibration_version = r.has("", "json_calibration_version")
                                     ? r.integer("", "json_calibration_version", 0, 1000)
                                     : 0;
  }
  const OusterMetaReader fr{nested ? root : root["data_format"], source, nested};
  const char* fsec = nested ? kFormatSec : "";

  auto& f = m.format;
  f.pixels_per_column = fr.integer(fsec, "pixels_per_column", 1, 1024);
  f.columns_per_packet = fr.integer(fsec, "columns_per_packet", 1, 1 << 12);
  f.columns_per_frame = fr.integer(fsec, "columns_per_frame", 1, 1 << 16);
  if (f.columns_per_frame % f.columns_per_packet != 0)
    throw InputError(source, InputError::field("columns_per_packet"),
                     "expected a divisor of columns_per_frame (" + std::to_string(f.columns_per_frame) + ")");
  const auto window = fr.numbers(fsec, "column_window", 2);
  for (double w : window)
    if (w != std::floor(w) || w < 0 || w >= f.columns_per_frame)
      throw InputError(source, InputError::field("column_window"),
                       "expected two integer measurement ids in [0, columns_per_frame)");
  f.column_window_first = static_cast<int>(window[0]);
  f.column_window_last = static_cast<int>(window[1]);
  const auto shifts = fr.numbers(fsec, "pixel_shift_by_row", static_cast<std::size_t>(f.pixels_per_column));
  for (double s : shifts) f.pixel_shift_by_row.push_back(static_cast<int>(s));
  // udp_profile_lidar: in data_format since firmware 2.2; absent before = LEGACY.
  if (fr.has(fsec, "udp_profile_lidar"))
    f.udp_profile_lidar = ouster_profile_from_name(fr.string(fsec, "udp_profile_lidar"), source);
  else if (nested && r.has(kConfig, "udp_profile_lidar"))
    f.udp_profile_lidar = ouster_profile_from_name(r.string(kConfig, "udp_profile_lidar"), source);
  if (fr.has(fsec, "udp_profile_imu")) f.udp_profile_imu = fr.string(fsec, "udp_profile_imu");

  const auto H = static_cast<std::size_t>(f.pixels_per_column);
  OusterBeamIntrinsics b = ouster_beam_intrinsics(root, source, H);
  m.beam_altitude_angles_deg = std::move(b.beam_altitude_angles_deg);
  m.beam_azimuth_angles_deg = std::move(b.beam_azimuth_angles_deg);
  m.lidar_origin_to_beam_origin_mm = b.lidar_origin_to_beam_origin_mm;
  m.lidar_to_sensor_transform = b.lidar_to_sensor_transform;
  m.imu_to_sensor_transform = r.matrix(kImu, "imu_to_sensor_transform");
  m.prod_line = r.string(kInfo, "prod_line");
  m.lidar_mode = r.string(kConfig, "lidar_mode");
  m.udp_port_lidar = r.integer(kConfig, "udp_port_lidar", 0, 65535);
  m.udp_port_imu = r.integer(kConfig, "udp_port_imu", 0, 65535);

  int mode_columns = 0;
  ouster_parse_lidar_mode(m.lidar_mode, source, mode_columns, m.rate_hz);
  if (mode_columns != f.columns_per_frame)
    throw InputError(source, InputError::field("columns_per_frame"),
                     "expected " + std::to_string(mode_columns) + " (lidar_mode " + m.lidar_mode + ")");
  return m;
}

OusterMetadata read_ouster_metadata(const std::string& path) {
  return parse_ouster_metadata(ouster_read_file(path), path);
}

}  // namespace georeg::io
