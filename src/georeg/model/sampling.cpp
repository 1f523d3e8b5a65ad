#include "georeg/model/sampling.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "georeg/common/error.h"
#include "georeg/model/dem.h"

namespace georeg::model {

const char* sample_source_name(SampleSource s) {
  switch (s) {
    case SampleSource::kWall: return "wall";
    case SampleSource::kRoof: return "roof";
    case SampleSource::kGround: return "ground";
    case SampleSource::kClosure: return "closure";
    case SampleSource::kOther: return "other";
    case SampleSource::kTerrain: return "terrain";
    case SampleSource::kAlsWall: return "als_wall";
    case SampleSource::kAlsRoof: return "als_roof";
  }
  return "unknown";
}

int subdivision_parts(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                      const SamplingConfig& config) {
  const double area = 0.5 * (b - a).cross(c - a).norm();
  const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
  double n = std::max(1.0, std::ceil(std::sqrt(area / config.max_triangle_area_m2)));
  while (area / (n * n) > config.max_triangle_area_m2) n += 1.0;  // guard against rounding
  if (config.max_edge_m > 0.0) {
    double ne = std::max(1.0, std::ceil(longest / config.max_edge_m));
    while (longest / ne > config.max_edge_m) ne += 1.0;
    n = std::max(n, ne);
  }
  if (!(n * n <= config.max_subtriangles))
    throw InputError("model triangles", "",
                     "a triangle of " + std::to_string(area) + " m^2 (longest edge " + std::to_string(longest) +
                         " m) would need " + std::to_string(n * n) +
                         " sub-triangles, more than sampling.max_subtriangles; check the coordinates and units");
  return static_cast<int>(n);
}

// ---- deduplication -------------------------------------------------------------------

namespace {
constexpr std::int32_t kEmpty = std::numeric_limits<std::int32_t>::min();

std::uint64_t mix(std::int32_t x, std::int32_t y, std::int32_t z) {
  std::uint64_t h = static_cast<std::uint32_t>(x) * 0x9E3779B97F4A7C15ull;
  h ^= static_cast<std::uint32_t>(y) * 0xC2B2AE3D27D4EB4Full + (h << 6) + (h >> 2);
  h ^= static_cast<std::uint32_t>(z) * 0x165667B19E3779F9ull + (h << 6) + (h >> 2);
  h ^= h >> 31;
  h *= 0xBF58476D1CE4E5B9ull;
  return h ^ (h >> 29);
}

std::int32_t quantise(double v, double inv_q) {
  const double q = std::floor(v * inv_q + 0.5);
  if (!(std::abs(q) < 2.0e9))
    throw InputError("model samples", "",
                     "map-frame coordinate " + std::to_string(v) +
                         " m is too far from the origin for the deduplication grid; inputs far apart "
                         "(mixed CRSs or units?) or a bad --origin");
  return static_cast<std::int32_t>(q);
}
}  // namespace

VertexDeduplicator::VertexDeduplicator(double quantum_m) : inv_q_(1.0 / quantum_m) {
  slots_.assign(1024, Slot{kEmpty, 0, 0, false});
}

void VertexDeduplicator::grow() {
  std::vector<Slot> old(slots_.size() * 2, Slot{kEmpty, 0, 0, false});
  old.swap(slots_);
  const std::size_t mask = slots_.size() - 1;
  for (const Slot& s : old) {
    if (!s.used) continue;
    std::size_t k = mix(s.x, s.y, s.z) & mask;
    while (slots_[k].used) k = (k + 1) & mask;
    slots_[k] = s;
  }
}

bool VertexDeduplicator::insert(const Eigen::Vector3d& p) {
  const std::int32_t x = quantise(p.x(), inv_q_), y = quantise(p.y(), inv_q_), z = quantise(p.z(), inv_q_);
  if (2 * (size_ + 1) > slots_.size()) grow();
  const std::size_t mask = slots_.size() - 1;
  std::size_t k = mix(x, y, z) & mask;
  while (slots_[k].used) {
    if (slots_[k].x == x && slots_[k].y == y && slots_[k].z == z) return false;
    k = (k + 1) & mask;
  }
  slots_[k] = Slot{x, y, z, true};
  ++size_;
  return true;
}

// ---- triangles ----------------------------------------------------------------------------

void sample_triangles(std::span<const Triangle> triangles, const Eigen::Vector3d& origin,
                      const SamplingConfig& config, VertexDeduplicator& dedup, const SampleSink& sink,
                      SamplingStats* stats) {
  SamplingStats local;
  SamplingStats& st = stats ? *stats : local;
  for (const Triangle& t : triangles) {
    // [P] III-A: work in the map frame so the subdivision keeps mm precision.
    const Eigen::Vector3d a = t.a - origin, b = t.b - origin, c = t.c - origin;
    if (!a.allFinite() || !b.allFinite() || !c.allFinite()) {
      ++st.non_finite_triangles;
      continue;
    }
    ++st.triangles;
    const int n = subdivision_parts(a, b, c, config);  // [P] III-A: area <= 0.1 m^2
    st.subtriangles += static_cast<std::size_t>(n) * static_cast<std::size_t>(n);
    const SampleSource source = sample_source(t.type);
    for_each_subdivision_vertex(a, b, c, n, [&](const Eigen::Vector3d& p) {
      if (!dedup.insert(p)) {
        ++st.duplicates_removed;
        return;
      }
      ++st.triangle_samples;
      ++st.samples_per_source[static_cast<int>(source)];
      sink(p, source);
    });
  }
}

// ---- DEM -------------------------------------------------------------------------------------

DemSampleGrid dem_sample_grid(const Dem& dem, const Eigen::Vector3d& origin, const SamplingConfig& config) {
  DemSampleGrid g;
  if (dem.empty()) return g;
  const double spacing = std::sqrt(config.dem_cell_area_m2);  // [P] III-A: 0.1 m^2 cells
  const double w = dem.cols * dem.cell_x, h = dem.rows * dem.cell_y;
  g.nx = std::max(1, static_cast<int>(std::ceil(w / spacing - 1e-9)));
  g.ny = std::max(1, static_cast<int>(std::ceil(h / spacing - 1e-9)));
  g.dx = w / g.nx;
  g.dy = h / g.ny;
  g.x0 = dem.x_min - origin.x();
  g.y0 = dem.y_min() - origin.y();
  return g;
}

FootprintMask::FootprintMask(const DemSampleGrid& grid, const std::vector<const Polygon*>& polygons,
                             const Eigen::Vector3d& origin)
    : nx_(grid.nx) {
  if (grid.nx <= 0 || grid.ny <= 0) return;
  bits_.assign(static_cast<std::size_t>(grid.nx) * static_cast<std::size_t>(grid.ny), 0);
  std::vector<double> crossings;
  for (const Polygon* poly : polygons) {
    double ymin = std::numeric_limits<double>::infinity(), ymax = -ymin;
    for (const auto& ring : poly->rings)
      for (const auto& p : ring) ymin = std::min(ymin, p.y() - origin.y()), ymax = std::max(ymax, p.y() - origin.y());
    if (!(ymax > ymin)) continue;
    const int j0 = std::max(0, static_cast<int>(std::floor((ymin - grid.y0) / grid.dy - 0.5)));
    const int j1 = std::min(grid.ny - 1, static_cast<int>(std::ceil((ymax - grid.y0) / grid.dy - 0.5)));
    for (int j = j0; j <= j1; ++j) {
      const double y = grid.y(j);
      crossings.clear();
      for (const auto& ring : poly->rings) {
        for (std::size_t k = 0; k < ring.size(); ++k) {
          const Eigen::Vector3d& p = ring[k];
          const Eigen::Vector3d& q = ring[(k + 1) % ring.size()];
          const double py = p.y() - origin.y(), qy = q.y() - origin.y();
          if ((py <= y && y < qy) || (qy <= y && y < py)) {
            const double px = p.x() - origin.x(), qx = q.x() - origin.x();
            crossings.push_back(px + (y - py) * (qx - px) / (qy - py));
          }
        }
      }
      std::sort(crossings.begin(), crossings.end());
      for (std::size_t k = 0; k + 1 < crossings.size(); k += 2) {  // even-odd spans
        const int i0 = std::max(0, static_cast<int>(std::ceil((crossings[k] - grid.x0) / grid.dx - 0.5)));
        const int i1 = std::min(grid.nx - 1, static_cast<int>(std::ceil((crossings[k + 1] - grid.x0) / grid.dx - 0.5)) - 1);
        for (int i = i0; i <= i1; ++i) bits_[static_cast<std::size_t>(j) * grid.nx + i] = 1;
      }
    }
  }
}

std::size_t FootprintMask::count() const {
  return static_cast<std::size_t>(std::count(bits_.begin(), bits_.end(), std::uint8_t{1}));
}

void sample_dem(const Dem& dem, const Eigen::Vector3d& origin, const DemSampleGrid& grid, const FootprintMask* mask,
                const SampleSink& sink, SamplingStats* stats) {
  SamplingStats local;
  SamplingStats& st = stats ? *stats : local;
  const bool use_mask = mask && !mask->empty();
  for (int j = 0; j < grid.ny; ++j) {
    const double y = grid.y(j);
    for (int i = 0; i < grid.nx; ++i) {
      if (use_mask && mask->contains(i, j)) {
        ++st.dem_under_footprint;
        continue;
      }
      const double x = grid.x(i);
      const double h = dem.height_at(x + origin.x(), y + origin.y());  // [P] III-A bilinear
      if (std::isnan(h)) {
        ++st.dem_nodata;
        continue;
      }
      ++st.dem_samples;
      ++st.samples_per_source[static_cast<int>(SampleSource::kTerrain)];
      sink(Eigen::Vector3d(x, y, h - origin.z()), SampleSource::kTerrain);
    }
  }
}

}  // namespace georeg::model
