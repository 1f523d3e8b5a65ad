// A City from real LoD2 tiles (and optional DEM files).
#include "georeg/sim/world_from_model.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

#include "georeg/common/error.h"
#include "georeg/model/cityjson_reader.h"
#include "georeg/model/polygon_area.h"

namespace georeg::sim {
namespace {

constexpr double kFlatRoofNz = 0.996;  // roofs flatter than ~5° count as flat

/// Ground height and footprint centre of one building.
struct GroundSample {
  Eigen::Vector2d xy;
  double z;
};

model::Dem idw_dem(const std::vector<GroundSample>& samples, const Eigen::AlignedBox2d& box, const ModelCityConfig& c) {
  model::Dem d;
  d.source = "synthesised from building ground heights (IDW)";
  d.cell_x = d.cell_y = c.dem_cell_m;
  d.x_min = std::floor((box.min().x() - c.dem_margin_m) / c.dem_cell_m) * c.dem_cell_m;
  d.y_max = std::ceil((box.max().y() + c.dem_margin_m) / c.dem_cell_m) * c.dem_cell_m;
  d.cols = static_cast<int>(std::ceil((box.max().x() + c.dem_margin_m - d.x_min) / c.dem_cell_m));
  d.rows = static_cast<int>(std::ceil((d.y_max - (box.min().y() - c.dem_margin_m)) / c.dem_cell_m));
  d.z.assign(static_cast<std::size_t>(d.cols) * static_cast<std::size_t>(d.rows), 0.0f);
  const std::size_t k = std::min<std::size_t>(static_cast<std::size_t>(std::max(1, c.idw_neighbours)), samples.size());
  std::vector<std::pair<double, double>> dist(samples.size());  // (distance², z)
  for (int r = 0; r < d.rows; ++r)
    for (int col = 0; col < d.cols; ++col) {
      const Eigen::Vector2d p(d.center_x(col), d.center_y(r));
      for (std::size_t i = 0; i < samples.size(); ++i) dist[i] = {(samples[i].xy - p).squaredNorm(), samples[i].z};
      std::partial_sort(dist.begin(), dist.begin() + static_cast<std::ptrdiff_t>(k), dist.end());
      double wsum = 0.0, zsum = 0.0;
      for (std::size_t i = 0; i < k; ++i) {
        const double w = 1.0 / std::pow(std::max(dist[i].first, 1e-6), 0.5 * c.idw_power);
        wsum += w;
        zsum += w * dist[i].second;
      }
      d.at(col, r) = static_cast<float>(zsum / wsum);
    }
  return d;
}

}  // namespace

City city_from_model(const std::vector<std::string>& model_files, const std::vector<std::string>& dem_files,
                     const ModelCityConfig& config) {
  if (model_files.empty()) throw std::invalid_argument("city_from_model: no model files given");
  City city;
  city.synthetic = false;
  city.storey_height_m = config.storey_height_m;
  model::ReaderOptions opt;
  opt.crs_override = config.crs_override;
  for (const std::string& f : model_files) {
    model::CityModel m = model::read_city_model(f, opt);
    if (m.crs.empty())
      throw InputError(f, InputError::field("srsName"), "the model declares no CRS; set crs_override (e.g. EPSG:25832)");
    if (city.crs.empty() || city.lod2.empty()) city.crs = m.crs;
    else if (m.crs != city.crs)
      throw InputError(f, InputError::field("srsName"), "CRS " + m.crs + " differs from " + city.crs + " of the first file");
    for (auto& p : m.polygons)
      if (p.type != model::SurfaceType::kClosure && !p.rings.empty() && p.rings[0].size() >= 3)
        city.lod2.push_back(std::move(p));
  }
  if (city.lod2.empty()) throw InputError(model_files.front(), "", "no LoD2 polygons found in the model files");

  Eigen::AlignedBox2d box;
  double zmin = std::numeric_limits<double>::infinity();
  for (const auto& p : city.lod2)
    for (const auto& r : p.rings)
      for (const auto& v : r) {
        box.extend(v.head<2>());
        zmin = std::min(zmin, v.z());
      }
  city.bounds = box;

  // Buildings: footprint, ground height, roof height.
  std::map<std::string, std::size_t> index;
  std::vector<std::vector<const model::Polygon*>> groups;
  for (const auto& p : city.lod2) {
    auto [it, fresh] = index.try_emplace(p.building, groups.size());
    if (fresh) groups.emplace_back();
    groups[it->second].push_back(&p);
  }
  std::vector<GroundSample> samples;
  for (const auto& [id, gi] : index) {
    (void)id;
    const auto& g = groups[gi];
    BuildingInfo b;
    b.id = g.front()->building;
    const model::Polygon* ground = nullptr;
    double ground_area = 0.0, roof_min = std::numeric_limits<double>::infinity();
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    bool flat = true, any_roof = false;
    for (const model::Polygon* p : g) {
      for (const auto& v : p->rings[0]) {
        lo = std::min(lo, v.z());
        hi = std::max(hi, v.z());
      }
      if (p->type == model::SurfaceType::kGround) {
        const double a = model::polygon_area(*p);
        if (a > ground_area) {
          ground_area = a;
          ground = p;
        }
      } else if (p->type == model::SurfaceType::kRoof) {
        any_roof = true;
        Eigen::Vector3d n, c;
        if (model::polygon_plane(*p, &n, &c) && std::abs(n.z()) < kFlatRoofNz) flat = false;
        for (const auto& v : p->rings[0]) roof_min = std::min(roof_min, v.z());
      }
    }
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();
    if (ground) {
      for (const auto& r : ground->rings) {
        std::vector<Eigen::Vector2d> q;
        for (const auto& v : r) q.push_back(v.head<2>());
        b.footprint.push_back(std::move(q));
      }
      b.ground_z = std::numeric_limits<double>::infinity();
      for (const auto& v : ground->rings[0]) {
        b.ground_z = std::min(b.ground_z, v.z());
        centre += v.head<2>();
      }
      centre /= static_cast<double>(ground->rings[0].size());
    } else {
      std::size_t n = 0;
      for (const model::Polygon* p : g)
        for (const auto& v : p->rings[0]) {
          centre += v.head<2>();
          ++n;
        }
      centre /= static_cast<double>(n);
      b.ground_z = lo;
    }
    b.top_z = hi;
    b.eave_z = any_roof ? roof_min : hi;
    b.roof = flat ? RoofShape::kFlat : RoofShape::kGabled;
    b.storeys = std::max(1, static_cast<int>(std::floor((b.eave_z - b.ground_z) / config.storey_height_m + 0.25)));
    samples.push_back({centre, b.ground_z});
    city.buildings.push_back(std::move(b));
  }

  if (!dem_files.empty()) {
    city.dem = model::load_dem(dem_files, city.crs);
  } else {
    city.dem = idw_dem(samples, box, config);
  }
  city.origin = Eigen::Vector3d(std::floor(box.min().x() / config.origin_rounding_m) * config.origin_rounding_m,
                                std::floor(box.min().y() / config.origin_rounding_m) * config.origin_rounding_m,
                                std::floor(zmin / config.origin_rounding_m) * config.origin_rounding_m);
  return city;
}

}  // namespace georeg::sim
