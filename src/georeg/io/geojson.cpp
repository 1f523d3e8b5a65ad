#include "georeg/io/geojson.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "georeg/common/error.h"

namespace georeg::io {
namespace {

std::string position(const GeoVertex& v) {
  if (!std::isfinite(v.lon_deg) || !std::isfinite(v.lat_deg) || !std::isfinite(v.h_m))
    throw std::invalid_argument("GeoJSON: non-finite coordinate at t = " + std::to_string(v.t));
  char b[96];
  std::snprintf(b, sizeof b, "[%.9f,%.9f,%.4f]", v.lon_deg, v.lat_deg, v.h_m);
  return b;
}

std::string quoted(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    if (static_cast<unsigned char>(c) < 0x20) {
      char b[8];
      std::snprintf(b, sizeof b, "\\u%04x", c);
      o += b;
      continue;
    }
    o += c;
  }
  return o + "\"";
}

/// Shortest text that reads back to the same double; null for NaN / inf.
std::string number(double x) {
  if (!std::isfinite(x)) return "null";
  char b[40];
  const auto r = std::to_chars(b, b + sizeof b, x);
  return std::string(b, r.ptr);
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  if (!out) throw InputError(path, "", "cannot write the GeoJSON file");
}

}  // namespace

void write_trajectory_geojson(const std::string& path, const std::vector<GeoVertex>& v, const std::string& name,
                              const std::string& source_crs) {
  if (v.size() < 2) throw std::invalid_argument("GeoJSON trajectory needs at least 2 vertices");
  std::string s = "{\"type\":\"FeatureCollection\",\"features\":[{\"type\":\"Feature\",\"properties\":{";
  s += "\"name\":" + quoted(name) + ",\"source_crs\":" + quoted(source_crs) + ",\"t_start\":" + number(v.front().t) +
       ",\"t_end\":" + number(v.back().t) + ",\"vertices\":" + std::to_string(v.size()) + ",\"times\":[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? "," : "") + number(v[i].t);
  s += "]},\"geometry\":{\"type\":\"LineString\",\"coordinates\":[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ",\n" : "\n") + position(v[i]);
  s += "]}}]}\n";
  write_text(path, s);
}

void write_regions_geojson(const std::string& path, const std::vector<GeoRegion>& regions) {
  std::string s = "{\"type\":\"FeatureCollection\",\"features\":[";
  for (std::size_t k = 0; k < regions.size(); ++k) {
    const auto& r = regions[k];
    if (r.ring.size() < 3) throw std::invalid_argument("GeoJSON polygon needs at least 3 vertices");
    s += (k ? ",\n" : "\n");
    s += "{\"type\":\"Feature\",\"properties\":{";
    bool first = true;
    for (const auto& [key, x] : r.numbers) {
      s += (first ? "" : ",") + quoted(key) + ":" + number(x);
      first = false;
    }
    for (const auto& [key, x] : r.strings) {
      s += (first ? "" : ",") + quoted(key) + ":" + quoted(x);
      first = false;
    }
    s += "},\"geometry\":{\"type\":\"Polygon\",\"coordinates\":[[";
    for (const auto& p : r.ring) s += position(p) + ",";
    s += position(r.ring.front()) + "]]}}";
  }
  s += "]}\n";
  write_text(path, s);
}

}  // namespace georeg::io
