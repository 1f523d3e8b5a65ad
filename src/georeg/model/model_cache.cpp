#include "georeg/model/model_cache.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "georeg/common/error.h"
#include "georeg/common/log.h"
#include "georeg/io/las.h"
#include "georeg/io/ply.h"

namespace georeg::model {
namespace {

/// Key order kept as written, so model.json reads like the stats it holds.
using cache_json = nlohmann::ordered_json;
namespace fs = std::filesystem;

constexpr char kMagic[8] = {'G', 'E', 'O', 'R', 'E', 'G', 'M', 'C'};
constexpr char kEnd[8] = {'G', 'E', 'O', 'R', 'E', 'G', 'N', 'D'};
constexpr std::uint32_t kByteOrder = 0x01020304u;

// ---- stats <-> JSON --------------------------------------------------------------

cache_json vec3(const Eigen::Vector3d& v) { return cache_json::array({v.x(), v.y(), v.z()}); }

cache_json to_json(const ModelStats& s) {
  cache_json j;
  cache_json inputs = cache_json::array();
  for (const auto& f : s.files)
    inputs.push_back({{"path", f.path}, {"kind", f.kind}, {"crs", f.crs}, {"items", f.items}, {"seconds", f.seconds}});
  j["inputs"] = inputs;
  cache_json polys;
  for (int t = 0; t < kNumSurfaceTypes; ++t)
    polys[surface_type_name(static_cast<SurfaceType>(t))] = {{"count", s.polygons_per_type[t]},
                                                             {"area_m2", s.area_per_type_m2[t]}};
  j["polygons"] = polys;
  j["read"] = {{"buildings", s.read.buildings},
               {"polygons_read", s.read.polygons_read},
               {"duplicates_skipped", s.read.duplicates_skipped},
               {"degenerate_skipped", s.read.degenerate_skipped},
               {"non_planar", s.read.non_planar},
               {"closure_skipped", s.read.closure_skipped},
               {"log_messages_suppressed", s.read.log_messages_suppressed},
               {"notes", s.read.notes}};
  j["triangulation"] = {{"polygons", s.triangulation.polygons},
                        {"triangles", s.triangulation.triangles},
                        {"degenerate", s.triangulation.degenerate},
                        {"rejected", s.triangulation.rejected},
                        {"non_planar", s.triangulation.non_planar},
                        {"zero_area_triangles_dropped", s.triangulation.zero_area_triangles_dropped}};
  cache_json per_source;
  for (int k = 0; k < kNumSampleSources; ++k)
    per_source[sample_source_name(static_cast<SampleSource>(k))] = s.sampling.samples_per_source[k];
  j["sampling"] = {{"triangles", s.sampling.triangles},
                   {"subtriangles", s.sampling.subtriangles},
                   {"triangle_samples", s.sampling.triangle_samples},
                   {"duplicates_removed", s.sampling.duplicates_removed},
                   {"non_finite_triangles", s.sampling.non_finite_triangles},
                   {"dem_samples", s.sampling.dem_samples},
                   {"dem_nodata", s.sampling.dem_nodata},
                   {"dem_under_footprint", s.sampling.dem_under_footprint},
                   {"per_source", per_source}};
  j["dem"] = {{"cols", s.dem_cols},
              {"rows", s.dem_rows},
              {"cell_m", s.dem_cell_m},
              {"valid_cells", s.dem_valid_cells},
              {"holes",
               {{"filled_holes", s.dem_holes.filled_holes},
                {"filled_cells", s.dem_holes.filled_cells},
                {"open_holes", s.dem_holes.open_holes},
                {"open_cells", s.dem_holes.open_cells},
                {"open_area_m2", s.dem_holes.open_area_m2}}}};
  j["als"] = {{"points_read", s.als.points_read},       {"roof_points", s.als.roof_points},
              {"non_finite", s.als.non_finite},         {"roofs", s.als.roofs},
              {"small_clusters", s.als.small_clusters}, {"outline_edges", s.als.outline_edges},
              {"wall_lines", s.als.wall_lines},         {"lines_without_dem", s.als.lines_without_dem},
              {"low_walls", s.als.low_walls},           {"wall_samples", s.als.wall_samples},
              {"roof_samples", s.als.roof_samples}};
  j["samples"] = s.samples;
  cache_json levels = cache_json::array();
  for (std::size_t l = 0; l < s.surfel_cells.size(); ++l)
    levels.push_back({{"cell_m", s.surfel_cell_sizes[l]}, {"cells", s.surfel_cells[l]}, {"surfels", s.surfels[l]}});
  j["surfel_levels"] = levels;
  j["height_map_filled_cells"] = s.height_map_filled;
  j["memory_bytes"] = s.memory_bytes;
  j["build_seconds"] = s.seconds;
  j["stage_seconds"] = s.stage_seconds;
  return j;
}

template <class T>
void get(const cache_json& j, const char* key, T& out) {
  if (j.contains(key)) out = j.at(key).get<T>();
}

ModelStats stats_from_json(const cache_json& j) {
  ModelStats s;
  for (const auto& f : j.at("inputs"))
    s.files.push_back({f.at("path").get<std::string>(), f.at("kind").get<std::string>(), f.at("crs").get<std::string>(),
                       f.at("items").get<std::size_t>(), f.at("seconds").get<double>()});
  for (int t = 0; t < kNumSurfaceTypes; ++t) {
    const cache_json& p = j.at("polygons").at(surface_type_name(static_cast<SurfaceType>(t)));
    s.polygons_per_type[t] = p.at("count").get<std::size_t>();
    s.area_per_type_m2[t] = p.at("area_m2").get<double>();
  }
  const cache_json& r = j.at("read");
  get(r, "buildings", s.read.buildings);
  get(r, "polygons_read", s.read.polygons_read);
  get(r, "duplicates_skipped", s.read.duplicates_skipped);
  get(r, "degenerate_skipped", s.read.degenerate_skipped);
  get(r, "non_planar", s.read.non_planar);
  get(r, "closure_skipped", s.read.closure_skipped);
  get(r, "log_messages_suppressed", s.read.log_messages_suppressed);
  get(r, "notes", s.read.notes);
  const cache_json& t = j.at("triangulation");
  get(t, "polygons", s.triangulation.polygons);
  get(t, "triangles", s.triangulation.triangles);
  get(t, "degenerate", s.triangulation.degenerate);
  get(t, "rejected", s.triangulation.rejected);
  get(t, "non_planar", s.triangulation.non_planar);
  get(t, "zero_area_triangles_dropped", s.triangulation.zero_area_triangles_dropped);
  const cache_json& sa = j.at("sampling");
  get(sa, "triangles", s.sampling.triangles);
  get(sa, "subtriangles", s.sampling.subtriangles);
  get(sa, "triangle_samples", s.sampling.triangle_samples);
  get(sa, "duplicates_removed", s.sampling.duplicates_removed);
  get(sa, "non_finite_triangles", s.sampling.non_finite_triangles);
  get(sa, "dem_samples", s.sampling.dem_samples);
  get(sa, "dem_nodata", s.sampling.dem_nodata);
  get(sa, "dem_under_footprint", s.sampling.dem_under_footprint);
  for (int k = 0; k < kNumSampleSources; ++k)
    get(sa.at("per_source"), sample_source_name(static_cast<SampleSource>(k)), s.sampling.samples_per_source[k]);
  const cache_json& d = j.at("dem");
  get(d, "cols", s.dem_cols);
  get(d, "rows", s.dem_rows);
  get(d, "cell_m", s.dem_cell_m);
  get(d, "valid_cells", s.dem_valid_cells);
  const cache_json& h = d.at("holes");
  get(h, "filled_holes", s.dem_holes.filled_holes);
  get(h, "filled_cells", s.dem_holes.filled_cells);
  get(h, "open_holes", s.dem_holes.open_holes);
  get(h, "open_cells", s.dem_holes.open_cells);
  get(h, "open_area_m2", s.dem_holes.open_area_m2);
  const cache_json& a = j.at("als");
  get(a, "points_read", s.als.points_read);
  get(a, "roof_points", s.als.roof_points);
  get(a, "non_finite", s.als.non_finite);
  get(a, "roofs", s.als.roofs);
  get(a, "small_clusters", s.als.small_clusters);
  get(a, "outline_edges", s.als.outline_edges);
  get(a, "wall_lines", s.als.wall_lines);
  get(a, "lines_without_dem", s.als.lines_without_dem);
  get(a, "low_walls", s.als.low_walls);
  get(a, "wall_samples", s.als.wall_samples);
  get(a, "roof_samples", s.als.roof_samples);
  get(j, "samples", s.samples);
  for (const auto& l : j.at("surfel_levels")) {
    s.surfel_cell_sizes.push_back(l.at("cell_m").get<double>());
    s.surfel_cells.push_back(l.at("cells").get<std::size_t>());
    s.surfels.push_back(l.at("surfels").get<std::size_t>());
  }
  get(j, "height_map_filled_cells", s.height_map_filled);
  get(j, "memory_bytes", s.memory_bytes);
  get(j, "build_seconds", s.seconds);
  get(j, "stage_seconds", s.stage_seconds);
  return s;
}

cache_json summary(const BuiltModel& m) {
  cache_json j;
  j["format"] = "georeg model";
  j["format_version"] = kModelCacheVersion;
  j["crs"] = m.crs;
  j["crs_name"] = crs_display_name(m.crs);
  j["crs_wkt"] = m.crs_wkt;
  j["origin"] = vec3(m.origin);
  if (!m.bounds_map.isEmpty())
    j["bounds_world"] = {{"min", vec3(Eigen::Vector3d(m.bounds_map.min() + m.origin))},
                          {"max", vec3(Eigen::Vector3d(m.bounds_map.max() + m.origin))}};
  j["height_map"] = {{"nx", m.height_map.nx()},
                     {"ny", m.height_map.ny()},
                     {"cell_m", m.height_map.cell_size()},
                     {"x_min_world", m.height_map.x_min() + m.origin.x()},
                     {"y_min_world", m.height_map.y_min() + m.origin.y()}};
  j["stats"] = to_json(m.stats);
  return j;
}

// ---- binary helpers -------------------------------------------------------------------

template <class T>
void put(std::ostream& o, const T& v) {
  o.write(reinterpret_cast<const char*>(&v), sizeof(T));
}

class CacheReader {
 public:
  CacheReader(std::istream& in, const std::string& path) : in_(in), path_(path) {}
  template <class T>
  T get(const char* what) {
    T v;
    bytes(&v, sizeof(T), what);
    return v;
  }
  void bytes(void* out, std::size_t n, const char* what) {
    const std::uint64_t at = offset();
    in_.read(static_cast<char*>(out), static_cast<std::streamsize>(n));
    if (static_cast<std::size_t>(in_.gcount()) != n)
      throw InputError(path_, InputError::byte(at),
                       std::string("truncated model cache: expected ") + what + " (" + std::to_string(n) + " bytes)");
  }
  std::uint64_t offset() { return static_cast<std::uint64_t>(in_.tellg()); }
  [[noreturn]] void fail(std::uint64_t at, const std::string& msg) { throw InputError(path_, InputError::byte(at), msg); }

 private:
  std::istream& in_;
  const std::string& path_;
};

std::string human_bytes(double b) {
  char buf[32];
  if (b >= 1024.0 * 1024.0 * 1024.0)
    std::snprintf(buf, sizeof buf, "%.2f GiB", b / (1024.0 * 1024.0 * 1024.0));
  else
    std::snprintf(buf, sizeof buf, "%.1f MiB", b / (1024.0 * 1024.0));
  return buf;
}

}  // namespace

// ---- cache ----------------------------------------------------------------------------------

void save_model_cache(const std::string& path, const BuiltModel& m) {
  std::ofstream o(path, std::ios::binary | std::ios::trunc);
  if (!o) throw std::runtime_error("cannot write the model cache " + path);
  std::vector<char> buffer(std::size_t{1} << 20);
  o.rdbuf()->pubsetbuf(buffer.data(), static_cast<std::streamsize>(buffer.size()));
  o.write(kMagic, sizeof kMagic);
  put(o, kModelCacheVersion);
  put(o, kByteOrder);
  const std::string js = summary(m).dump();
  put(o, static_cast<std::uint64_t>(js.size()));
  o.write(js.data(), static_cast<std::streamsize>(js.size()));
  for (int i = 0; i < 3; ++i) put(o, m.origin[i]);
  const Eigen::Vector3d lo = m.bounds_map.isEmpty() ? Eigen::Vector3d::Zero() : Eigen::Vector3d(m.bounds_map.min());
  const Eigen::Vector3d hi = m.bounds_map.isEmpty() ? Eigen::Vector3d::Zero() : Eigen::Vector3d(m.bounds_map.max());
  for (int i = 0; i < 3; ++i) put(o, lo[i]);
  for (int i = 0; i < 3; ++i) put(o, hi[i]);
  const HeightMap& h = m.height_map;
  put(o, h.x_min());
  put(o, h.y_min());
  put(o, h.cell_size());
  put(o, static_cast<std::int32_t>(h.nx()));
  put(o, static_cast<std::int32_t>(h.ny()));
  o.write(reinterpret_cast<const char*>(h.data().data()), static_cast<std::streamsize>(h.data().size() * sizeof(float)));
  // The model is only registered against: its surfels, not the cell accumulators (read-only on load).
  m.surfels.serialize(o, surfel::SurfelMap::CellData::kDrop);
  o.write(kEnd, sizeof kEnd);
  o.flush();
  if (!o) throw std::runtime_error("writing the model cache " + path + " failed");
}

BuiltModel load_model_cache(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open the model cache; build it with `georeg model build --out DIR`");
  std::vector<char> buffer(std::size_t{1} << 20);
  in.rdbuf()->pubsetbuf(buffer.data(), static_cast<std::streamsize>(buffer.size()));
  CacheReader r(in, path);
  char magic[8];
  r.bytes(magic, sizeof magic, "the magic 'GEOREGMC'");
  if (std::memcmp(magic, kMagic, sizeof magic) != 0) r.fail(0, "not a georeg model cache (magic 'GEOREGMC' expected)");
  const auto version = r.get<std::uint32_t>("the format version");
  if (version != kModelCacheVersion)
    throw InputError(path, InputError::field("format_version"),
                     "model cache format version " + std::to_string(version) + ", this georeg reads version " +
                         std::to_string(kModelCacheVersion) + "; rebuild it with `georeg model build`");
  if (r.get<std::uint32_t>("the byte-order mark") != kByteOrder)
    r.fail(12, "byte-order mark mismatch: the cache was written on a big-endian machine");
  const std::uint64_t json_at = r.offset();
  const auto json_len = r.get<std::uint64_t>("the summary length");
  if (json_len > (std::uint64_t{1} << 30)) r.fail(json_at, "implausible summary length " + std::to_string(json_len));
  std::string js(json_len, '\0');
  r.bytes(js.data(), js.size(), "the JSON summary");
  BuiltModel m;
  try {
    const cache_json j = cache_json::parse(js);
    m.crs = j.at("crs").get<std::string>();
    m.crs_wkt = j.at("crs_wkt").get<std::string>();
    m.stats = stats_from_json(j.at("stats"));
  } catch (const cache_json::exception& e) {
    r.fail(json_at + 8, std::string("bad JSON summary: ") + e.what());
  }
  for (int i = 0; i < 3; ++i) m.origin[i] = r.get<double>("the origin");
  Eigen::Vector3d lo, hi;
  for (int i = 0; i < 3; ++i) lo[i] = r.get<double>("the bounds");
  for (int i = 0; i < 3; ++i) hi[i] = r.get<double>("the bounds");
  m.bounds_map = Eigen::AlignedBox3d(lo, hi);
  const std::uint64_t hm_at = r.offset();
  const auto x_min = r.get<double>("the height map corner");
  const auto y_min = r.get<double>("the height map corner");
  const auto cell = r.get<double>("the height map cell size");
  const auto nx = r.get<std::int32_t>("the height map size");
  const auto ny = r.get<std::int32_t>("the height map size");
  if (!(cell > 0.0) || nx < 0 || ny < 0 || static_cast<double>(nx) * ny > 4.0e9 || !std::isfinite(x_min) ||
      !std::isfinite(y_min))
    r.fail(hm_at, "inconsistent height map header (cell " + std::to_string(cell) + ", " + std::to_string(nx) + " x " +
                      std::to_string(ny) + ")");
  m.height_map = HeightMap(x_min, y_min, cell, nx, ny);
  r.bytes(m.height_map.data().data(), m.height_map.data().size() * sizeof(float), "the height map cells");
  const std::uint64_t surfel_at = r.offset();
  try {
    m.surfels = surfel::SurfelMap::deserialize(in, path + " (surfel map at byte " + std::to_string(surfel_at) + ")");
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    r.fail(surfel_at, std::string("bad surfel map: ") + e.what());
  }
  const std::uint64_t end_at = r.offset();
  char end[8];
  r.bytes(end, sizeof end, "the end marker 'GEOREGND'");
  if (std::memcmp(end, kEnd, sizeof end) != 0) r.fail(end_at, "end marker 'GEOREGND' expected");
  return m;
}

std::string model_cache_path(const std::string& dir_or_file) {
  if (fs::is_directory(dir_or_file)) return (fs::path(dir_or_file) / kModelCacheFileName).string();
  return dir_or_file;
}

// ---- outputs ----------------------------------------------------------------------------------

ModelOutputs write_model_outputs(const BuiltModel& m, const std::string& dir, const ModelOutputOptions& options) {
  fs::create_directories(dir);
  ModelOutputs out;
  Stopwatch sw;
  out.cache = (fs::path(dir) / kModelCacheFileName).string();
  save_model_cache(out.cache, m);
  spdlog::info("wrote {} in {:.2f} s", out.cache, sw.seconds());
  const HeightMap& h = m.height_map;
  const RasterView view{h.data().data(), h.nx(), h.ny(), h.x_min() + m.origin.x(), h.y_min() + m.origin.y(),
                        h.cell_size(), true};
  if (options.geotiff && !h.empty()) {
    sw.reset();
    // GeoTIFF heights are world heights (map z + origin z), as a GIS expects.
    std::vector<float> world(h.data().size());
    for (std::size_t i = 0; i < world.size(); ++i)
      world[i] = std::isnan(h.data()[i]) ? h.data()[i] : static_cast<float>(h.data()[i] + m.origin.z());
    RasterView wv = view;
    wv.data = world.data();
    out.geotiff = (fs::path(dir) / "height_map.tif").string();
    write_geotiff(out.geotiff, wv, m.crs_wkt.empty() ? m.crs : m.crs_wkt, options.tiff);
    spdlog::info("wrote {} in {:.2f} s", out.geotiff, sw.seconds());
  }
  if (options.png && !h.empty()) {
    sw.reset();
    out.png = (fs::path(dir) / "height_map.png").string();
    write_png_preview(out.png, view, options.preview, m.origin.z());
    spdlog::info("wrote {} in {:.2f} s", out.png, sw.seconds());
  }
  out.json = (fs::path(dir) / "model.json").string();
  {
    std::ofstream j(out.json);
    j << model_summary_json(m) << "\n";
    if (!j) throw std::runtime_error("cannot write " + out.json);
  }
  if (!options.cloud.empty()) {
    if (m.cloud.empty()) throw std::invalid_argument("write_model_outputs: no cloud kept (set ModelSources::keep_cloud)");
    sw.reset();
    if (options.cloud == "ply") {
      out.cloud = (fs::path(dir) / "model_cloud.ply").string();
      io::write_map_ply(out.cloud, m.cloud, io::MapPlyInfo{m.origin, m.crs});
    } else if (options.cloud == "las") {
      out.cloud = (fs::path(dir) / "model_cloud.las").string();
      io::LasWriteOptions lo;
      lo.wkt = m.crs_wkt;
      io::write_las_cloud(out.cloud, m.cloud, m.origin, lo);
    } else {
      throw InputError("--cloud", "", "unknown cloud format '" + options.cloud + "'; expected ply or las");
    }
    spdlog::info("wrote {} ({} points) in {:.2f} s", out.cloud, m.cloud.size(), sw.seconds());
  }
  return out;
}

std::string model_summary_json(const BuiltModel& m) { return summary(m).dump(2); }

std::string model_info_text(const BuiltModel& m) {
  const ModelStats& s = m.stats;
  std::ostringstream o;
  char buf[512];
  o << "CRS:      " << crs_display_name(m.crs) << "\n";
  std::snprintf(buf, sizeof buf, "origin:   %.3f %.3f %.3f (world = map + origin)\n", m.origin.x(), m.origin.y(),
                m.origin.z());
  o << buf;
  if (!m.bounds_map.isEmpty()) {
    const Eigen::Vector3d lo = m.bounds_map.min() + m.origin, hi = m.bounds_map.max() + m.origin;
    std::snprintf(buf, sizeof buf, "bounds:   x %.2f .. %.2f, y %.2f .. %.2f, z %.2f .. %.2f (%.0f x %.0f m)\n", lo.x(),
                  hi.x(), lo.y(), hi.y(), lo.z(), hi.z(), hi.x() - lo.x(), hi.y() - lo.y());
    o << buf;
  }
  o << "inputs:\n";
  for (const auto& f : s.files) {
    std::snprintf(buf, sizeof buf, "  %-8s %s: %zu %s, CRS %s, %.2f s\n", f.kind.c_str(), f.path.c_str(), f.items,
                  f.kind == "dem" ? "cells with data" : f.kind == "als" ? "points" : "polygons",
                  f.crs.empty() ? "(none declared)" : f.crs.c_str(), f.seconds);
    o << buf;
  }
  o << "polygons per surface type:\n";
  for (int t = 0; t < kNumSurfaceTypes; ++t) {
    std::snprintf(buf, sizeof buf, "  %-8s %8zu  %12.1f m^2\n", surface_type_name(static_cast<SurfaceType>(t)),
                  s.polygons_per_type[t], s.area_per_type_m2[t]);
    o << buf;
  }
  std::snprintf(buf, sizeof buf,
                "read:     %zu buildings, %zu polygons read; skipped: %zu duplicates, %zu degenerate, %zu closure; "
                "%zu non-planar (kept); %zu library messages suppressed\n",
                s.read.buildings, s.read.polygons_read, s.read.duplicates_skipped, s.read.degenerate_skipped,
                s.read.closure_skipped, s.read.non_planar, s.read.log_messages_suppressed);
  o << buf;
  for (const auto& [k, v] : s.read.notes) o << "          " << k << ": " << v << "\n";
  std::snprintf(buf, sizeof buf,
                "triangles: %zu from %zu polygons; %zu degenerate, %zu rejected, %zu non-planar, %zu zero-area dropped\n",
                s.triangulation.triangles, s.triangulation.polygons, s.triangulation.degenerate,
                s.triangulation.rejected, s.triangulation.non_planar, s.triangulation.zero_area_triangles_dropped);
  o << buf;
  std::snprintf(buf, sizeof buf, "samples:  %zu total (%zu sub-triangles <= 0.1 m^2, %zu duplicate vertices removed)\n",
                s.samples, s.sampling.subtriangles, s.sampling.duplicates_removed);
  o << buf;
  for (int k = 0; k < kNumSampleSources; ++k)
    if (s.sampling.samples_per_source[k] > 0) {
      std::snprintf(buf, sizeof buf, "  %-8s %zu\n", sample_source_name(static_cast<SampleSource>(k)),
                    s.sampling.samples_per_source[k]);
      o << buf;
    }
  if (s.dem_cols > 0) {
    std::snprintf(buf, sizeof buf,
                  "DEM:      %zu x %zu cells of %.3f m, %zu with data; %zu holes filled (%zu cells), %zu left empty "
                  "(%zu cells, %.1f m^2); %zu samples dropped under footprints, %zu grid points without data\n",
                  s.dem_cols, s.dem_rows, s.dem_cell_m, s.dem_valid_cells, s.dem_holes.filled_holes,
                  s.dem_holes.filled_cells, s.dem_holes.open_holes, s.dem_holes.open_cells, s.dem_holes.open_area_m2,
                  s.sampling.dem_under_footprint, s.sampling.dem_nodata);
    o << buf;
  }
  if (s.als.points_read > 0) {
    std::snprintf(buf, sizeof buf,
                  "ALS:      %zu points, %zu roof points, %zu roofs (%zu small clusters dropped), %zu wall lines "
                  "(%zu without DEM, %zu too low), %zu wall + %zu roof samples\n",
                  s.als.points_read, s.als.roof_points, s.als.roofs, s.als.small_clusters, s.als.wall_lines,
                  s.als.lines_without_dem, s.als.low_walls, s.als.wall_samples, s.als.roof_samples);
    o << buf;
  }
  o << "surfels per level:\n";
  for (std::size_t l = 0; l < s.surfel_cells.size(); ++l) {
    std::snprintf(buf, sizeof buf, "  %6.2f m: %10zu cells, %10zu surfels\n", s.surfel_cell_sizes[l], s.surfel_cells[l],
                  s.surfels[l]);
    o << buf;
  }
  std::snprintf(buf, sizeof buf, "height map: %d x %d cells of %.3f m, %zu filled\n", m.height_map.nx(),
                m.height_map.ny(), m.height_map.cell_size(), s.height_map_filled);
  o << buf;
  o << "memory:   " << human_bytes(static_cast<double>(s.memory_bytes)) << " (surfel map + height map)\n";
  std::snprintf(buf, sizeof buf, "built in: %.2f s (", s.seconds);
  o << buf;
  bool first = true;
  for (const auto& [k, v] : s.stage_seconds) {
    std::snprintf(buf, sizeof buf, "%s%s %.2f", first ? "" : ", ", k.c_str(), v);
    o << buf;
    first = false;
  }
  o << ")\n";
  return o.str();
}

}  // namespace georeg::model
