#include "georeg/model/model_builder.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>

#include "georeg/common/error.h"
#include "georeg/common/log.h"
#include "georeg/io/las.h"
#include "georeg/model/citygml_reader.h"
#include "georeg/model/cityjson_reader.h"
#include "georeg/model/polygon_area.h"
#include "georeg/model/raster_io.h"

namespace georeg::model {
namespace {

void add_read_stats(ReadStats& sum, const ReadStats& s) {
  sum.buildings += s.buildings;
  sum.polygons_read += s.polygons_read;
  sum.duplicates_skipped += s.duplicates_skipped;
  sum.degenerate_skipped += s.degenerate_skipped;
  sum.non_planar += s.non_planar;
  sum.closure_skipped += s.closure_skipped;
  sum.log_messages_suppressed += s.log_messages_suppressed;
  for (const auto& [k, v] : s.notes) sum.notes[k] += v;
}

/// Where the world CRS came from, for error messages.
struct WorldCrs {
  std::string crs;     ///< user form or WKT; empty = not known yet
  std::string source;  ///< "--crs" or the file that declared it
  void adopt(const std::string& c, const std::string& from) {
    if (crs.empty() && !c.empty()) crs = c, source = from;
  }
  /// A file declaring `declared` ("" = none) must agree with the world CRS.
  void check(const std::string& declared, const std::string& path) const {
    if (declared.empty()) {
      if (crs.empty())
        throw InputError(path, "", "declares no CRS (srsName / referenceSystem / GeoKeys) and none was given; "
                                   "pass --crs EPSG:NNNN");
      spdlog::info("{}: no CRS declared, taken to be {}", path, crs_display_name(crs));
      return;
    }
    if (!same_horizontal_crs(declared, crs))
      throw InputError(path, "", "CRS " + crs_display_name(declared) + " differs from " + crs_display_name(crs) +
                                     " (from " + source + "); every input must be in one CRS");
  }
};

std::string las_crs(const io::LasHeader& h) {
  if (!h.wkt.empty()) return h.wkt;
  if (h.epsg > 0) return "EPSG:" + std::to_string(h.epsg);
  return "";
}

/// Streams samples into the surfel map in batches (and into the cloud when asked).
class SampleStream {
 public:
  SampleStream(surfel::SurfelMap& map, BuiltModel& model, bool keep_cloud, int batch)
      : map_(map), model_(model), keep_cloud_(keep_cloud), batch_size_(static_cast<std::size_t>(batch)) {
    batch_.reserve(batch_size_);
  }
  void operator()(const Eigen::Vector3d& p, SampleSource s) {
    batch_.push_back(p);
    model_.bounds_map.extend(p);
    ++count_;
    if (keep_cloud_) {
      model_.cloud.xyz.push_back(p.cast<float>());
      model_.cloud.label.push_back(static_cast<std::uint8_t>(sample_label(s)));
      model_.cloud_source.push_back(static_cast<std::uint8_t>(s));
    }
    if (batch_.size() >= batch_size_) flush();
  }
  void flush() {
    if (batch_.empty()) return;
    map_.add(batch_, Eigen::Isometry3d::Identity());  // levels in parallel
    batch_.clear();
  }
  std::size_t count() const { return count_; }

 private:
  surfel::SurfelMap& map_;
  BuiltModel& model_;
  bool keep_cloud_;
  std::size_t batch_size_;
  std::vector<Eigen::Vector3d> batch_;
  std::size_t count_ = 0;
};

}  // namespace

sensors::Label sample_label(SampleSource s) {
  return s == SampleSource::kTerrain || s == SampleSource::kGround ? sensors::Label::kGround
                                                                    : sensors::Label::kBuilding;
}

BuiltModel build_model(const ModelSources& sources, const ModelBuildConfig& config) {
  Stopwatch total;
  surfel::validate(config.surfels);
  BuiltModel out;
  out.surfels = surfel::SurfelMap(config.surfels);
  ModelStats& st = out.stats;
  if (sources.citygml.empty() && sources.cityjson.empty() && sources.dem.empty() && sources.als.empty())
    throw InputError("model build", "", "no input files; give at least one CityGML, CityJSON, DEM or LAS file");

  WorldCrs world;
  if (!sources.crs.empty()) {
    crs_to_wkt(sources.crs, "--crs");  // validates
    world.adopt(sources.crs, "--crs");
  }

  // ---- 1. model files → polygons ([P] III-A) ----
  Stopwatch sw;
  std::vector<Polygon> polygons;
  std::vector<std::pair<std::string, std::string>> model_crs;  // path, declared CRS
  const auto read_models = [&](const std::vector<std::string>& paths, const char* kind, bool json) {
    for (const std::string& path : paths) {
      Stopwatch fsw;
      CityModel m = json ? read_cityjson(path, config.reader) : read_citygml(path, config.reader);
      world.adopt(m.crs, path);
      model_crs.emplace_back(path, m.crs);
      add_read_stats(st.read, m.stats);
      st.files.push_back({path, kind, m.crs, m.polygons.size(), fsw.seconds()});
      polygons.insert(polygons.end(), std::make_move_iterator(m.polygons.begin()),
                      std::make_move_iterator(m.polygons.end()));
    }
  };
  read_models(sources.citygml, "citygml", false);
  read_models(sources.cityjson, "cityjson", true);
  st.stage_seconds["read_models"] = sw.seconds();

  // ---- 2. DEM ----
  sw.reset();
  Dem dem;
  if (!sources.dem.empty()) {
    dem = load_dem(sources.dem, world.crs, config.dem);
    world.adopt(dem.crs_wkt, sources.dem.front());
    st.files.push_back({dem.source, "dem", dem.crs_wkt.empty() ? "" : crs_display_name(dem.crs_wkt),
                        dem.valid_cells(), sw.seconds()});
    st.dem_cols = static_cast<std::size_t>(dem.cols);
    st.dem_rows = static_cast<std::size_t>(dem.rows);
    st.dem_cell_m = dem.cell_x;
    st.dem_valid_cells = dem.valid_cells();
    st.dem_holes = dem.holes;
  }
  st.stage_seconds["read_dem"] = sw.seconds();

  // ---- 3. ALS roof points (world, roof classes only; streamed per chunk) ----
  sw.reset();
  std::vector<Eigen::Vector3d> als_world;
  for (const std::string& path : sources.als) {
    Stopwatch fsw;
    io::LasReader reader(path);
    const std::string crs = las_crs(reader.header());
    world.adopt(crs, path);
    world.check(crs, path);
    io::LasPoints chunk;
    const std::size_t before = als_world.size();
    std::size_t points = 0;
    while (reader.read(chunk, std::size_t{1} << 20) > 0) {
      points += chunk.size();
      // Origin 0 here: world coordinates, shifted into the map frame below.
      std::vector<Eigen::Vector3d> roof =
          select_roof_points(chunk.xyz, chunk.classification, Eigen::Vector3d::Zero(), config.als, &st.als);
      als_world.insert(als_world.end(), roof.begin(), roof.end());
    }
    st.files.push_back({path, "als", crs.empty() ? "" : crs_display_name(crs), points, fsw.seconds()});
    spdlog::info("{}: {} points, {} of roof classes", path, points, als_world.size() - before);
  }
  st.stage_seconds["read_als"] = sw.seconds();

  // ---- CRS consistency of the model files (now that the world CRS is known) ----
  for (const auto& [path, crs] : model_crs) world.check(crs, path);
  out.crs = world.crs;
  out.crs_wkt = world.crs.empty() ? std::string() : crs_to_wkt(world.crs, world.source);

  // ---- origin: lower-left corner of everything, rounded down (DESIGN.md §2) ----
  if (sources.origin) {
    out.origin = *sources.origin;
  } else {
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
    for (const Polygon& p : polygons)
      for (const auto& ring : p.rings)
        for (const auto& v : ring) lo = lo.cwiseMin(v);
    if (!dem.empty()) {
      lo.x() = std::min(lo.x(), dem.x_min);
      lo.y() = std::min(lo.y(), dem.y_min());
      for (float z : dem.z)
        if (!std::isnan(z)) lo.z() = std::min(lo.z(), static_cast<double>(z));
    }
    for (const auto& p : als_world) lo = lo.cwiseMin(p);
    for (int i = 0; i < 3; ++i)
      out.origin[i] = std::isfinite(lo[i]) ? std::floor(lo[i] / config.origin_step_m) * config.origin_step_m : 0.0;
  }
  spdlog::info("model CRS {}, origin {:.3f} {:.3f} {:.3f}", crs_display_name(out.crs), out.origin.x(), out.origin.y(),
               out.origin.z());

  // ---- 4. polygons → triangles ----
  sw.reset();
  for (const Polygon& p : polygons) {
    const int t = static_cast<int>(p.type);
    ++st.polygons_per_type[t];
    st.area_per_type_m2[t] += polygon_area(p);
  }
  std::vector<Triangle> triangles = triangulate(polygons, &st.triangulation, config.triangulation);
  st.stage_seconds["triangulate"] = sw.seconds();

  // ---- 5. samples → surfel map (streamed) ----
  sw.reset();
  SampleStream stream(out.surfels, out, sources.keep_cloud, config.stream_batch);
  const SampleSink sink = [&stream](const Eigen::Vector3d& p, SampleSource s) { stream(p, s); };
  {
    VertexDeduplicator dedup(config.sampling.dedup_quantum_m);
    Progress progress("sampling model triangles", triangles.size(), sources.quiet);
    constexpr std::size_t kChunk = 4096;
    for (std::size_t i = 0; i < triangles.size(); i += kChunk) {
      const std::size_t n = std::min(kChunk, triangles.size() - i);
      sample_triangles(std::span<const Triangle>(triangles.data() + i, n), out.origin, config.sampling, dedup, sink,
                       &st.sampling);  // [P] III-A
      if (i + n < triangles.size()) progress.update(i + n);
    }
    progress.finish();
  }
  st.stage_seconds["sample_triangles"] = sw.seconds();

  sw.reset();
  if (!dem.empty()) {
    const DemSampleGrid grid = dem_sample_grid(dem, out.origin, config.sampling);
    FootprintMask mask;
    if (config.sampling.drop_dem_under_footprints) {
      std::vector<const Polygon*> ground;
      for (const Polygon& p : polygons)
        if (p.type == SurfaceType::kGround) ground.push_back(&p);
      if (!ground.empty()) mask = FootprintMask(grid, ground, out.origin);
    }
    spdlog::info("DEM samples: {} x {} grid, spacing {:.3f} x {:.3f} m", grid.nx, grid.ny, grid.dx, grid.dy);
    sample_dem(dem, out.origin, grid, &mask, sink, &st.sampling);  // [P] III-A
  }
  st.stage_seconds["sample_dem"] = sw.seconds();

  sw.reset();
  std::vector<Triangle> als_triangles;
  if (!als_world.empty()) {
    for (auto& p : als_world) p -= out.origin;  // map frame
    const std::vector<AlsRoof> roofs = build_als_roofs(als_world, config.als, &st.als);
    sample_als_walls(roofs, als_world, dem.empty() ? nullptr : &dem, out.origin, config.als,
                     std::sqrt(config.sampling.dem_cell_area_m2), sink, &als_triangles, &st.als);
    for (const AlsRoof& r : roofs) als_triangles.insert(als_triangles.end(), r.roof_triangles.begin(), r.roof_triangles.end());
    st.sampling.samples_per_source[static_cast<int>(SampleSource::kAlsWall)] += st.als.wall_samples;
    st.sampling.samples_per_source[static_cast<int>(SampleSource::kAlsRoof)] += st.als.roof_samples;
    spdlog::info("ALS: {} roofs, {} wall samples, {} roof samples", st.als.roofs, st.als.wall_samples,
                 st.als.roof_samples);
  }
  st.stage_seconds["als"] = sw.seconds();
  stream.flush();
  st.samples = stream.count();
  if (st.samples == 0)
    throw InputError("model build", "", "the inputs gave no samples (no polygons, no DEM data, no ALS roofs)");

  sw.reset();
  out.surfels.finalize();
  st.stage_seconds["surfels_finalize"] = sw.seconds();

  // ---- 6. 2D max-height map ([P] III-A / III-D) ----
  sw.reset();
  out.height_map = HeightMap::covering(out.bounds_map.min().x(), out.bounds_map.min().y(), out.bounds_map.max().x(),
                                       out.bounds_map.max().y(), config.height_map.cell_m,
                                       config.height_map.max_cells);
  for (const Triangle& t : triangles) out.height_map.rasterize(t.a - out.origin, t.b - out.origin, t.c - out.origin);
  for (const Triangle& t : als_triangles) out.height_map.rasterize(t.a, t.b, t.c);  // already map frame
  if (!dem.empty()) out.height_map.fill_from_dem(dem, out.origin);
  st.height_map_filled = out.height_map.filled_cells();
  st.stage_seconds["height_map"] = sw.seconds();

  // ---- stats ----
  for (std::size_t l = 0; l < out.surfels.num_levels(); ++l) {
    st.surfel_cell_sizes.push_back(out.surfels.cell_size(l));
    st.surfel_cells.push_back(out.surfels.num_cells(l));
    st.surfels.push_back(out.surfels.surfels(l).size());
  }
  st.memory_bytes = out.surfels.memory_bytes() + out.height_map.memory_bytes();
  st.seconds = total.seconds();
  spdlog::info("model: {} samples, height map {} x {} cells of {} m, built in {:.2f} s", st.samples,
               out.height_map.nx(), out.height_map.ny(), out.height_map.cell_size(), st.seconds);
  return out;
}

}  // namespace georeg::model
