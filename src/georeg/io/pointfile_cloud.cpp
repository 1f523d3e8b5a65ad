#include "georeg/io/pointfile_cloud.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "georeg/common/error.h"
#include "georeg/common/log.h"

namespace georeg::io {
namespace {

const Column* first_of(const PointTable& t, std::initializer_list<const char*> names) {
  for (const char* n : names) {
    if (const Column* c = t.find(n)) return c;
  }
  return nullptr;
}

double unit_scale(const std::string& unit, const Column& c, const std::string& source) {
  if (unit == "auto") return is_float(c.type()) ? 1.0 : 1e-9;
  if (unit == "s") return 1.0;
  if (unit == "ms") return 1e-3;
  if (unit == "us") return 1e-6;
  if (unit == "ns") return 1e-9;
  throw InputError(source, InputError::field("time_unit"),
                   "unknown time unit '" + unit + "', expected auto, s, ms, us or ns");
}

}  // namespace

sensors::PointCloud table_to_cloud(const PointTable& table, const std::string& source,
                                   const CloudFieldConfig& config, CloudConversionStats* stats) {
  CloudConversionStats st;
  const Column* cx = table.find("x");
  const Column* cy = table.find("y");
  const Column* cz = table.find("z");
  for (auto [c, n] : {std::pair{cx, "x"}, std::pair{cy, "y"}, std::pair{cz, "z"}}) {
    if (!c) throw InputError(source, InputError::field(n), std::string("missing coordinate column '") + n + "'");
  }
  const Column* ct = first_of(table, {"t", "time", "time_stamp", "timestamp"});
  const Column* cr = first_of(table, {"ring", "channel"});
  const Column* ci = table.find("intensity");
  const Column* cl = config.read_labels ? table.find("label") : nullptr;
  if (config.time_origin != "auto" && config.time_origin != "keep" && config.time_origin != "min") {
    throw InputError(source, InputError::field("time_origin"),
                     "unknown time origin '" + config.time_origin + "', expected auto, keep or min");
  }

  const std::size_t n = table.rows();
  const auto x = cx->to_double(), y = cy->to_double(), z = cz->to_double();
  std::vector<double> t;
  if (ct) {
    const double scale = unit_scale(config.time_unit, *ct, source);
    t = ct->to_double();
    double t_min = std::numeric_limits<double>::infinity(), t_max = -t_min;
    for (double& v : t) {
      v *= scale;
      if (std::isfinite(v)) {
        t_min = std::min(t_min, v);
        t_max = std::max(t_max, v);
      }
    }
    const bool absolute = std::max(std::abs(t_min), std::abs(t_max)) > config.absolute_time_threshold_s;
    if (std::isfinite(t_min) &&
        (config.time_origin == "min" || (config.time_origin == "auto" && absolute))) {
      st.time_offset_s = t_min;
    }
    st.time_column = ct->name();
  }
  if (cr) st.ring_column = cr->name();

  sensors::PointCloud cloud;
  cloud.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (config.drop_non_finite && !(std::isfinite(x[i]) && std::isfinite(y[i]) && std::isfinite(z[i]))) {
      ++st.dropped_non_finite;
      continue;
    }
    constexpr double kFloatMax = std::numeric_limits<float>::max();
    if (std::abs(x[i]) > kFloatMax || std::abs(y[i]) > kFloatMax || std::abs(z[i]) > kFloatMax) {
      throw InputError(source, InputError::field("x"),
                       "point " + std::to_string(i) + ": coordinate beyond the float range (expected a local frame)");
    }
    cloud.xyz.emplace_back(static_cast<float>(x[i]), static_cast<float>(y[i]), static_cast<float>(z[i]));
    if (ct) {
      const double v = t[i] - st.time_offset_s;
      if (!std::isfinite(v) || std::abs(v) > std::numeric_limits<float>::max()) {
        throw InputError(source, InputError::field(ct->name()),
                         "point " + std::to_string(i) + ": time " + std::to_string(t[i]) + " is not a finite number");
      }
      cloud.time_s.push_back(static_cast<float>(v));
    }
    if (cr) {
      const double r = cr->get(i);
      if (!(r >= 0.0 && r <= 65535.0) || r != std::floor(r)) {
        throw InputError(source, InputError::field(cr->name()),
                         "point " + std::to_string(i) + ": ring " + std::to_string(r) +
                             " is not an integer in 0..65535");
      }
      cloud.ring.push_back(static_cast<std::uint16_t>(r));
    }
    if (ci) {
      const double v = ci->get(i);
      cloud.intensity.push_back(std::abs(v) > std::numeric_limits<float>::max()
                                    ? static_cast<float>(std::copysign(std::numeric_limits<double>::infinity(), v))
                                    : static_cast<float>(v));
    }
    if (cl) {
      const double l = cl->get(i);
      if (!(l >= 0.0 && l < sensors::kNumLabels) || l != std::floor(l)) {
        throw InputError(source, InputError::field(cl->name()),
                         "point " + std::to_string(i) + ": label " + std::to_string(l) + " is not one of 0.." +
                             std::to_string(sensors::kNumLabels - 1) + " (DESIGN.md §5)");
      }
      cloud.label.push_back(static_cast<std::uint8_t>(l));
    }
  }
  if (st.dropped_non_finite > 0) {
    spdlog::debug("{}: dropped {} of {} points with non-finite coordinates", source, st.dropped_non_finite, n);
  }
  if (stats) *stats = st;
  return cloud;
}

}  // namespace georeg::io
