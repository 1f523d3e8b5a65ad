#include "georeg/geo/converter.h"

#include <cmath>
#include <mutex>
#include <stdexcept>

#include "georeg/common/error.h"
#include "georeg/common/log.h"
#include "georeg/geo/proj_handle.h"

namespace georeg::geo {

struct GeoConverter::Impl {
  std::mutex mutex;
  detail::ContextPtr ctx;
  SrsInfo srs;
  GeoConfig cfg;
  HeightMode mode = HeightMode::kAuto;  ///< resolved: kAuto here means "use `full`"
  detail::PjPtr horizontal;  ///< (lon, lat, h) -> (E, N, h): gnss_crs -> horizontal world CRS
  detail::PjPtr full;        ///< (lon, lat, h) -> (E, N, H): PROJ's exact compound operation
  detail::PjPtr geoid;       ///< vgridshift +multiplier=1: (lon, lat [rad], 0) -> N
  std::string geoid_grid;    ///< grid name or path in use
  std::string horizontal_name, height_source;

  PJ_COORD trans(PJ* p, PJ_DIRECTION dir, PJ_COORD c, const char* what) const {
    proj_errno_reset(p);
    const PJ_COORD out = proj_trans(p, dir, c);
    if (proj_errno(p) != 0 || !std::isfinite(out.v[0]) || !std::isfinite(out.v[1]) ||
        !std::isfinite(out.v[2]) || out.v[0] == HUGE_VAL) {
      const std::string err = detail::last_error(ctx.get());
      proj_errno_reset(p);
      throw std::invalid_argument(std::string("GeoConverter: ") + what + " (" + std::to_string(c.v[0]) +
                                  ", " + std::to_string(c.v[1]) + "): outside the domain of the operation" +
                                  (err.empty() ? "" : " (" + err + ")"));
    }
    return out;
  }

  void open_geoid() {
    if (geoid) return;
    geoid_grid = cfg.geoid_grid.empty() ? kDefaultGeoidGrid : cfg.geoid_grid;
    const std::string def = "+proj=vgridshift +grids=" + geoid_grid + " +multiplier=1";
    geoid.reset(proj_create(ctx.get(), def.c_str()));
    if (!geoid)
      throw InputError(geoid_grid, InputError::field("geoid_grid"),
                       "cannot open the geoid grid (" + detail::last_error(ctx.get()) +
                           "); expected a file path or a grid in PROJ's data folders "
                           "(Debian's proj-data ships egm96_15.gtx in /usr/share/proj)");
  }

  double undulation(double lat_deg, double lon_deg) {
    open_geoid();
    PJ_COORD c = proj_coord(lon_deg * M_PI / 180.0, lat_deg * M_PI / 180.0, 0.0, 0.0);
    proj_errno_reset(geoid.get());
    const PJ_COORD out = proj_trans(geoid.get(), PJ_FWD, c);
    if (proj_errno(geoid.get()) != 0 || !std::isfinite(out.v[2]) || out.v[2] == HUGE_VAL) {
      proj_errno_reset(geoid.get());
      throw std::invalid_argument("GeoConverter: lat " + std::to_string(lat_deg) + ", lon " +
                                  std::to_string(lon_deg) + " lies outside the geoid grid " +
                                  geoid_grid);
    }
    return out.v[2];
  }

  double offset(double lat_deg, double lon_deg) {
    switch (mode) {
      case HeightMode::kGeoidGrid: return undulation(lat_deg, lon_deg);
      case HeightMode::kConstantOffset: return cfg.height_offset_m;
      case HeightMode::kEllipsoidal: return 0.0;
      case HeightMode::kAuto: {
        const PJ_COORD out = trans(full.get(), PJ_FWD, proj_coord(lon_deg, lat_deg, 0.0, 0.0), "height offset");
        return -out.v[2];  // H at h = 0 is -N
      }
    }
    return 0.0;
  }
};

namespace {

void check_geodetic(double lat_deg, double lon_deg, double h_m) {
  if (!std::isfinite(lat_deg) || !std::isfinite(lon_deg) || !std::isfinite(h_m) ||
      std::abs(lat_deg) > 90.0 || std::abs(lon_deg) > 360.0)
    throw std::invalid_argument("GeoConverter: invalid geodetic coordinate lat " +
                                std::to_string(lat_deg) + ", lon " + std::to_string(lon_deg) +
                                ", h " + std::to_string(h_m) +
                                " (expected finite, |lat| <= 90, |lon| <= 360)");
}

std::string accuracy_text(double a) {
  return a < 0 ? "unknown accuracy" : "accuracy " + std::to_string(a) + " m";
}

/// The first exact (instantiable, non-ballpark) operation, normalised to
/// lon/lat -> E/N axis order; nullptr when PROJ offers none.
detail::PjPtr exact_operation(PJ_CONTEXT* ctx, const std::string& src, const std::string& dst,
                              std::vector<OperationInfo>* infos, std::size_t* chosen) {
  std::vector<detail::PjPtr> ops;
  *infos = detail::collect_operations(ctx, src, dst, &ops);
  for (std::size_t i = 0; i < infos->size(); ++i) {
    if (!(*infos)[i].instantiable || (*infos)[i].ballpark) continue;
    detail::PjPtr norm(proj_normalize_for_visualization(ctx, ops[i].get()));
    if (!norm) continue;
    *chosen = i;
    return norm;
  }
  return nullptr;
}

}  // namespace

GeoConverter::GeoConverter(const std::string& world_crs, const GeoConfig& config)
    : impl_(std::make_shared<Impl>()) {
  Impl& m = *impl_;
  m.ctx = detail::make_context();
  m.cfg = config;
  m.srs = parse_srs_name(world_crs, world_crs);
  PJ_CONTEXT* ctx = m.ctx.get();

  {
    detail::PjPtr gnss(proj_create(ctx, config.gnss_crs.c_str()));
    if (!gnss || proj_get_type(gnss.get()) != PJ_TYPE_GEOGRAPHIC_3D_CRS)
      throw InputError(config.gnss_crs, InputError::field("gnss_crs"),
                       "expected a geographic 3D CRS (lat, lon, ellipsoidal height) such as EPSG:4979");
    detail::PjPtr world = detail::epsg_crs(ctx, m.srs.horizontal_epsg);
    if (!world || proj_get_type(world.get()) != PJ_TYPE_PROJECTED_CRS)
      throw InputError(world_crs, InputError::field("crs"),
                       m.srs.normalized + " is not a projected CRS; the world frame needs one "
                       "(e.g. EPSG:25832, ETRS89 / UTM 32N)");
  }

  std::vector<OperationInfo> infos;
  std::size_t chosen = 0;
  m.horizontal = exact_operation(ctx, config.gnss_crs, m.srs.normalized, &infos, &chosen);
  if (!m.horizontal)
    throw InputError(config.gnss_crs + " -> " + m.srs.normalized, InputError::field("crs"),
                     "PROJ offers only ballpark (datum shift ignored) or not installed "
                     "horizontal operations; refusing them. Candidates:" +
                         detail::describe_operations(infos));
  m.horizontal_name = infos[chosen].name + " (" + accuracy_text(infos[chosen].accuracy_m) + ")";

  m.mode = config.height_mode;
  switch (config.height_mode) {
    case HeightMode::kAuto: {
      std::string why;
      if (m.srs.has_vertical()) {
        std::vector<OperationInfo> vinfos;
        std::size_t vchosen = 0;
        m.full = exact_operation(ctx, config.gnss_crs, m.srs.compound(), &vinfos, &vchosen);
        if (m.full) {
          m.height_source = "PROJ operation '" + vinfos[vchosen].name + "' (" +
                            accuracy_text(vinfos[vchosen].accuracy_m) + ")";
          break;
        }
        why = "PROJ offers no exact height transformation from " + config.gnss_crs + " to " +
              m.srs.compound() + " (" + m.srs.vertical_name +
              ") on this system, only ballpark ones (H = h) or ones whose grids are not installed; "
              "refused. Candidates:" + detail::describe_operations(vinfos) + "\n";
      } else {
        why = m.srs.original + " names no vertical CRS; world heights are taken as geoid heights. ";
      }
      m.mode = HeightMode::kGeoidGrid;
      m.open_geoid();
      m.height_source = why + "Using H = h - N with N from the geoid grid " + m.geoid_grid +
                        (m.geoid_grid == kDefaultGeoidGrid ? " (EGM96)" : "");
      if (!m.srs.geoid_name.empty())
        m.height_source += "; the CRS names the geoid " + m.srs.geoid_name +
                           ": configure geoid_grid with it for cm-level heights (EGM96 differs "
                           "by decimetres up to ~1 m)";
      if (m.srs.has_vertical()) spdlog::warn("geo: {}", m.height_source);
      else spdlog::info("geo: {}", m.height_source);
      break;
    }
    case HeightMode::kGeoidGrid:
      m.open_geoid();
      m.height_source = "H = h - N with N from the geoid grid " + m.geoid_grid + " (configured)";
      break;
    case HeightMode::kConstantOffset:
      if (!std::isfinite(config.height_offset_m))
        throw InputError("geo config", InputError::field("height_offset_m"),
                         "expected a finite constant geoid undulation [m]");
      m.height_source = "H = h - " + std::to_string(config.height_offset_m) +
                        " m (configured constant offset)";
      break;
    case HeightMode::kEllipsoidal:
      m.height_source = "H = h (world heights are ellipsoidal, configured)";
      break;
  }
  spdlog::debug("geo: {} -> {}: horizontal {}; height {}", config.gnss_crs, m.srs.compound(),
                m.horizontal_name, m.height_source);
}

GeoConverter::~GeoConverter() = default;
GeoConverter::GeoConverter(const GeoConverter&) = default;
GeoConverter& GeoConverter::operator=(const GeoConverter&) = default;
GeoConverter::GeoConverter(GeoConverter&&) noexcept = default;
GeoConverter& GeoConverter::operator=(GeoConverter&&) noexcept = default;

Eigen::Vector3d GeoConverter::to_world(double lat_deg, double lon_deg, double h_m) const {
  check_geodetic(lat_deg, lon_deg, h_m);
  Impl& m = *impl_;
  std::lock_guard lock(m.mutex);
  if (m.full) {
    const PJ_COORD w = m.trans(m.full.get(), PJ_FWD, proj_coord(lon_deg, lat_deg, h_m, 0.0), "to_world");
    return {w.v[0], w.v[1], w.v[2]};
  }
  const PJ_COORD w = m.trans(m.horizontal.get(), PJ_FWD, proj_coord(lon_deg, lat_deg, h_m, 0.0), "to_world");
  return {w.v[0], w.v[1], h_m - m.offset(lat_deg, lon_deg)};
}

Geodetic GeoConverter::to_geodetic(const Eigen::Vector3d& world) const {
  if (!world.allFinite())
    throw std::invalid_argument("GeoConverter::to_geodetic: non-finite world coordinate");
  Impl& m = *impl_;
  std::lock_guard lock(m.mutex);
  if (m.full) {
    const PJ_COORD g = m.trans(m.full.get(), PJ_INV, proj_coord(world.x(), world.y(), world.z(), 0.0), "to_geodetic");
    return {g.v[1], g.v[0], g.v[2]};
  }
  const PJ_COORD g = m.trans(m.horizontal.get(), PJ_INV, proj_coord(world.x(), world.y(), 0.0, 0.0), "to_geodetic");
  return {g.v[1], g.v[0], world.z() + m.offset(g.v[1], g.v[0])};
}

double GeoConverter::height_offset(double lat_deg, double lon_deg) const {
  check_geodetic(lat_deg, lon_deg, 0.0);
  std::lock_guard lock(impl_->mutex);
  return impl_->offset(lat_deg, lon_deg);
}

double GeoConverter::geoid_undulation(double lat_deg, double lon_deg) const {
  check_geodetic(lat_deg, lon_deg, 0.0);
  std::lock_guard lock(impl_->mutex);
  return impl_->undulation(lat_deg, lon_deg);
}

double GeoConverter::meridian_convergence(double lat_deg, double lon_deg) const {
  check_geodetic(lat_deg, lon_deg, 0.0);
  // Direction of true north in the grid by central differences along the
  // meridian; the projection is conformal, so this angle is the convergence.
  constexpr double kStepDeg = 1e-4;  // ~11 m: truncation O(step^2) far below 1e-9 rad
  Impl& m = *impl_;
  std::lock_guard lock(m.mutex);
  const PJ_COORD a = m.trans(m.horizontal.get(), PJ_FWD, proj_coord(lon_deg, lat_deg - kStepDeg, 0, 0), "convergence");
  const PJ_COORD b = m.trans(m.horizontal.get(), PJ_FWD, proj_coord(lon_deg, lat_deg + kStepDeg, 0, 0), "convergence");
  const double dE = b.v[0] - a.v[0], dN = b.v[1] - a.v[1];
  return std::atan2(dN, dE) - M_PI / 2.0;
}

const SrsInfo& GeoConverter::world_srs() const { return impl_->srs; }
const GeoConfig& GeoConverter::config() const { return impl_->cfg; }
std::string GeoConverter::horizontal_operation() const { return impl_->horizontal_name; }
std::string GeoConverter::height_source() const { return impl_->height_source; }

}  // namespace georeg::geo
