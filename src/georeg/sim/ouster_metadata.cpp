#include "georeg/sim/ouster_metadata.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include "georeg/common/error.h"

namespace georeg::sim {
namespace {

using nlohmann::json;

const json* find_path(const json& root, std::initializer_list<const char*> path) {
  const json* node = &root;
  for (const char* key : path) {
    if (!node->is_object()) return nullptr;
    auto it = node->find(key);
    if (it == node->end()) return nullptr;
    node = &*it;
  }
  return node;
}

/// The first of the candidate locations that exists (legacy flat, then nested layout).
const json* find_any(const json& root, std::initializer_list<std::initializer_list<const char*>> paths) {
  for (auto p : paths)
    if (const json* n = find_path(root, p)) return n;
  return nullptr;
}

std::vector<double> number_array(const json* node, const std::string& source, const std::string& name,
                                 std::size_t expected_size) {
  if (!node) throw InputError(source, InputError::field(name), "missing (expected an array of numbers)");
  if (!node->is_array()) throw InputError(source, InputError::field(name), "expected an array of numbers");
  if (expected_size && node->size() != expected_size)
    throw InputError(source, InputError::field(name),
                     "expected " + std::to_string(expected_size) + " numbers, got " + std::to_string(node->size()));
  std::vector<double> out;
  out.reserve(node->size());
  for (std::size_t i = 0; i < node->size(); ++i) {
    const json& e = (*node)[i];
    if (!e.is_number() || !std::isfinite(e.get<double>()))
      throw InputError(source, InputError::field(name + "[" + std::to_string(i) + "]"), "expected a finite number");
    out.push_back(e.get<double>());
  }
  return out;
}

}  // namespace

OusterBeams load_ouster_metadata(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "", "cannot open the Ouster metadata file");
  json root;
  try {
    root = json::parse(in);
  } catch (const json::parse_error& e) {
    throw InputError(path, InputError::byte(e.byte), std::string("malformed JSON: ") + e.what());
  }
  if (!root.is_object()) throw InputError(path, InputError::byte(0), "expected a JSON object");

  OusterBeams b;
  b.source = path;
  b.altitude_deg = number_array(
      find_any(root, {{"beam_altitude_angles"}, {"beam_intrinsics", "beam_altitude_angles"}}), path,
      "beam_altitude_angles", 0);
  if (b.altitude_deg.empty())
    throw InputError(path, InputError::field("beam_altitude_angles"), "expected at least one beam");
  b.azimuth_deg = number_array(find_any(root, {{"beam_azimuth_angles"}, {"beam_intrinsics", "beam_azimuth_angles"}}),
                               path, "beam_azimuth_angles", b.altitude_deg.size());
  for (std::size_t i = 0; i < b.altitude_deg.size(); ++i)
    if (std::abs(b.altitude_deg[i]) > 90.0)
      throw InputError(path, InputError::field("beam_altitude_angles[" + std::to_string(i) + "]"),
                       "expected an elevation within [-90, 90] degrees");

  const json* n = find_any(root, {{"lidar_origin_to_beam_origin_mm"},
                                  {"beam_intrinsics", "lidar_origin_to_beam_origin_mm"}});
  if (!n || !n->is_number() || !std::isfinite(n->get<double>()) || n->get<double>() < 0.0)
    throw InputError(path, InputError::field("lidar_origin_to_beam_origin_mm"),
                     "expected a non-negative number [mm]");
  b.lidar_origin_to_beam_origin_mm = n->get<double>();

  const std::vector<double> m = number_array(
      find_any(root, {{"lidar_to_sensor_transform"}, {"lidar_intrinsics", "lidar_to_sensor_transform"}}), path,
      "lidar_to_sensor_transform", 16);
  Eigen::Matrix4d T;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) T(r, c) = m[static_cast<std::size_t>(4 * r + c)];
  const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-3 || std::abs(R.determinant() - 1.0) > 1e-3 ||
      T.row(3) != Eigen::RowVector4d(0, 0, 0, 1))
    throw InputError(path, InputError::field("lidar_to_sensor_transform"),
                     "expected a row-major 4x4 rigid transform (rotation + translation in mm)");
  b.lidar_to_sensor.linear() = R;
  b.lidar_to_sensor.translation() = T.topRightCorner<3, 1>() * 1e-3;

  // lidar_mode "1024x10": columns per frame x frame rate.
  const json* mode = find_any(root, {{"lidar_mode"}, {"config_params", "lidar_mode"}});
  if (mode) {
    if (!mode->is_string()) throw InputError(path, InputError::field("lidar_mode"), "expected a string like \"1024x10\"");
    const std::string s = mode->get<std::string>();
    const auto x = s.find('x');
    try {
      if (x == std::string::npos) throw std::invalid_argument("no x");
      std::size_t used = 0;
      b.columns = std::stoi(s.substr(0, x), &used);
      if (used != x) throw std::invalid_argument("trailing");
      b.rate_hz = std::stod(s.substr(x + 1), &used);
      if (used != s.size() - x - 1) throw std::invalid_argument("trailing");
    } catch (const std::exception&) {
      throw InputError(path, InputError::field("lidar_mode"), "expected \"<columns>x<rate>\", got \"" + s + "\"");
    }
    if (b.columns <= 0 || b.rate_hz <= 0.0)
      throw InputError(path, InputError::field("lidar_mode"), "expected positive columns and rate, got \"" + s + "\"");
  }
  if (const json* cpf = find_any(root, {{"data_format", "columns_per_frame"}}); cpf && cpf->is_number_integer())
    if (mode == nullptr) b.columns = cpf->get<int>();
  if (const json* prod = find_any(root, {{"prod_line"}, {"sensor_info", "prod_line"}}); prod && prod->is_string())
    b.product = prod->get<std::string>();
  return b;
}

double encoder_angle_rad(const OusterBeams& beams, int column) {
  return 2.0 * std::numbers::pi * (1.0 - static_cast<double>(column) / beams.columns);
}

Eigen::Vector3d beam_direction(const OusterBeams& beams, int column, int ring) {
  const double theta_e = encoder_angle_rad(beams, column);
  const double theta_a = -2.0 * std::numbers::pi * beams.azimuth_deg[static_cast<std::size_t>(ring)] / 360.0;
  const double phi = 2.0 * std::numbers::pi * beams.altitude_deg[static_cast<std::size_t>(ring)] / 360.0;
  return {std::cos(theta_e + theta_a) * std::cos(phi), std::sin(theta_e + theta_a) * std::cos(phi), std::sin(phi)};
}

Eigen::Vector3d beam_origin(const OusterBeams& beams, int column) {
  const double theta_e = encoder_angle_rad(beams, column);
  const double n = beams.lidar_origin_to_beam_origin_mm * 1e-3;
  return {n * std::cos(theta_e), n * std::sin(theta_e), 0.0};
}

Eigen::Vector3d ouster_xyz(const OusterBeams& beams, int column, int ring, double range_m) {
  const double n = beams.lidar_origin_to_beam_origin_mm * 1e-3;
  return beam_origin(beams, column) + (range_m - n) * beam_direction(beams, column, ring);
}

}  // namespace georeg::sim
