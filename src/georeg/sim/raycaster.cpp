// Embree 3 scene of the true world: one static scene (labelled triangle mesh
// + ground grid as quads) instanced into a top-level scene next to one
// instance per moving object, so set_time() only rebuilds the top level.
#include "georeg/sim/raycaster.h"

#include <embree3/rtcore.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace georeg::sim {
namespace {

constexpr std::size_t kStream = 256;  // rays per rtcIntersect1M call

void embree_error(void* /*user*/, RTCError code, const char* str) {
  spdlog::error("embree error {}: {}", static_cast<int>(code), str ? str : "");
}

void set_transform(RTCGeometry g, const Eigen::Isometry3d& T) {
  // RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR: 4 columns of 3 floats.
  float m[12];
  const Eigen::Matrix4d M = T.matrix();
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 3; ++r) m[3 * c + r] = static_cast<float>(M(r, c));
  rtcSetGeometryTransform(g, 0, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, m);
}

RTCScene mesh_scene(RTCDevice device, const Mesh& mesh) {
  RTCScene scene = rtcNewScene(device);
  if (!mesh.triangles.empty()) {
    RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                          3 * sizeof(float), mesh.vertices.size()));
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
      for (int k = 0; k < 3; ++k) v[3 * i + static_cast<std::size_t>(k)] = mesh.vertices[i][k];
    auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                               3 * sizeof(unsigned), mesh.triangles.size()));
    for (std::size_t i = 0; i < mesh.triangles.size(); ++i)
      for (int k = 0; k < 3; ++k) idx[3 * i + static_cast<std::size_t>(k)] = static_cast<unsigned>(mesh.triangles[i][k]);
    rtcCommitGeometry(g);
    rtcAttachGeometryByID(scene, g, 0);
    rtcReleaseGeometry(g);
  }
  rtcCommitScene(scene);
  return scene;
}

// Closest point on triangle abc to p (Ericson, Real-Time Collision Detection 5.1.5).
Eigen::Vector3f closest_on_triangle(const Eigen::Vector3f& p, const Eigen::Vector3f& a, const Eigen::Vector3f& b,
                                    const Eigen::Vector3f& c) {
  const Eigen::Vector3f ab = b - a, ac = c - a, ap = p - a;
  const float d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Eigen::Vector3f bp = p - b;
  const float d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const float vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + (d1 / (d1 - d3)) * ab;
  const Eigen::Vector3f cp = p - c;
  const float d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const float vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + (d2 / (d2 - d6)) * ac;
  const float va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const float denom = 1.0f / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

}  // namespace

struct RayCaster::Impl {
  const World* world = nullptr;
  RTCDevice device = nullptr;
  RTCScene static_scene = nullptr;  // geomID 0: mesh (triangles), 1: ground (quads)
  RTCScene top = nullptr;           // geomID 0: static instance, 1..: movers
  std::vector<RTCScene> prototypes;
  std::vector<RTCGeometry> mover_geoms;
  std::vector<Eigen::Matrix3f> mover_rotation;
  unsigned mesh_geom = RTC_INVALID_GEOMETRY_ID, ground_geom = RTC_INVALID_GEOMETRY_ID;
  double time = 0.0;

  ~Impl() {
    for (RTCGeometry g : mover_geoms) rtcReleaseGeometry(g);
    if (top) rtcReleaseScene(top);
    for (RTCScene s : prototypes) rtcReleaseScene(s);
    if (static_scene) rtcReleaseScene(static_scene);
    if (device) rtcReleaseDevice(device);
  }

  void decode(unsigned inst, unsigned geom, unsigned prim, float ngx, float ngy, float ngz, float dx, float dy,
              float dz, Hit* h) const {
    Eigen::Vector3f n(ngx, ngy, ngz);
    if (inst == 0 || inst == RTC_INVALID_GEOMETRY_ID) {
      if (geom == ground_geom) {
        h->label = sensors::Label::kGround;
      } else {
        h->label = world->mesh.labels[prim];
      }
    } else {
      const std::size_t m = inst - 1;
      h->label = world->movers[m].label;
      n = mover_rotation[m] * n;  // Ng is reported in the instance's object space
    }
    const float nn = n.norm();
    h->cos_incidence = nn > 0 ? std::abs(n.x() * dx + n.y() * dy + n.z() * dz) / nn : 1.0f;
  }
};

RayCaster::RayCaster(const World& world) : impl_(std::make_unique<Impl>()) {
  Impl& I = *impl_;
  I.world = &world;
  I.device = rtcNewDevice(nullptr);
  if (!I.device) throw std::runtime_error("embree: cannot create a device (error " +
                                          std::to_string(static_cast<int>(rtcGetDeviceError(nullptr))) + ")");
  rtcSetDeviceErrorFunction(I.device, embree_error, nullptr);

  // Static scene: labelled mesh + ground quads.
  I.static_scene = rtcNewScene(I.device);
  rtcSetSceneBuildQuality(I.static_scene, RTC_BUILD_QUALITY_MEDIUM);
  if (!world.mesh.triangles.empty()) {
    const Mesh& mesh = world.mesh;
    RTCGeometry g = rtcNewGeometry(I.device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                          3 * sizeof(float), mesh.vertices.size()));
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
      for (int k = 0; k < 3; ++k) v[3 * i + static_cast<std::size_t>(k)] = mesh.vertices[i][k];
    auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                               3 * sizeof(unsigned), mesh.triangles.size()));
    for (std::size_t i = 0; i < mesh.triangles.size(); ++i)
      for (int k = 0; k < 3; ++k)
        idx[3 * i + static_cast<std::size_t>(k)] = static_cast<unsigned>(mesh.triangles[i][k]);
    rtcCommitGeometry(g);
    I.mesh_geom = rtcAttachGeometry(I.static_scene, g);
    rtcReleaseGeometry(g);
  }
  const TerrainGrid& G = world.ground;
  if (G.nx >= 2 && G.ny >= 2) {
    RTCGeometry g = rtcNewGeometry(I.device, RTC_GEOMETRY_TYPE_QUAD);
    const std::size_t nv = static_cast<std::size_t>(G.nx) * static_cast<std::size_t>(G.ny);
    auto* v = static_cast<float*>(
        rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), nv));
    for (int iy = 0; iy < G.ny; ++iy)
      for (int ix = 0; ix < G.nx; ++ix) {
        const std::size_t i = static_cast<std::size_t>(iy) * static_cast<std::size_t>(G.nx) + static_cast<std::size_t>(ix);
        v[3 * i + 0] = static_cast<float>(G.x0 + ix * G.cell);
        v[3 * i + 1] = static_cast<float>(G.y0 + iy * G.cell);
        v[3 * i + 2] = G.z[i];
      }
    const std::size_t nq = static_cast<std::size_t>(G.nx - 1) * static_cast<std::size_t>(G.ny - 1);
    auto* q = static_cast<unsigned*>(
        rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT4, 4 * sizeof(unsigned), nq));
    std::size_t k = 0;
    for (int iy = 0; iy + 1 < G.ny; ++iy)
      for (int ix = 0; ix + 1 < G.nx; ++ix) {
        const unsigned v00 = static_cast<unsigned>(iy * G.nx + ix), v10 = v00 + 1;
        const unsigned v01 = v00 + static_cast<unsigned>(G.nx), v11 = v01 + 1;
        // Embree splits a quad into (v0, v1, v3) and (v2, v3, v1); this order
        // gives (v10, v11, v00) and (v01, v00, v11): TerrainGrid's diagonal v00-v11.
        q[4 * k + 0] = v10;
        q[4 * k + 1] = v11;
        q[4 * k + 2] = v01;
        q[4 * k + 3] = v00;
        ++k;
      }
    rtcCommitGeometry(g);
    I.ground_geom = rtcAttachGeometry(I.static_scene, g);
    rtcReleaseGeometry(g);
  }
  rtcCommitScene(I.static_scene);

  // Top level: the static scene once (identity), then the movers.
  I.top = rtcNewScene(I.device);
  rtcSetSceneFlags(I.top, RTC_SCENE_FLAG_DYNAMIC);
  {
    RTCGeometry inst = rtcNewGeometry(I.device, RTC_GEOMETRY_TYPE_INSTANCE);
    rtcSetGeometryInstancedScene(inst, I.static_scene);
    set_transform(inst, Eigen::Isometry3d::Identity());
    rtcCommitGeometry(inst);
    rtcAttachGeometryByID(I.top, inst, 0);
    rtcReleaseGeometry(inst);
  }
  for (const Mesh& p : world.prototypes) I.prototypes.push_back(mesh_scene(I.device, p));
  for (std::size_t m = 0; m < world.movers.size(); ++m) {
    const MovingObject& mo = world.movers[m];
    if (mo.prototype < 0 || static_cast<std::size_t>(mo.prototype) >= I.prototypes.size())
      throw std::invalid_argument("world: mover " + std::to_string(m) + " has no prototype mesh");
    RTCGeometry inst = rtcNewGeometry(I.device, RTC_GEOMETRY_TYPE_INSTANCE);
    rtcSetGeometryInstancedScene(inst, I.prototypes[static_cast<std::size_t>(mo.prototype)]);
    const Eigen::Isometry3d T = world.mover_pose(m, 0.0);
    set_transform(inst, T);
    rtcCommitGeometry(inst);
    rtcAttachGeometryByID(I.top, inst, static_cast<unsigned>(m + 1));
    I.mover_geoms.push_back(inst);
    I.mover_rotation.push_back(T.linear().cast<float>());
  }
  rtcCommitScene(I.top);
}

RayCaster::~RayCaster() = default;
RayCaster::RayCaster(RayCaster&&) noexcept = default;
RayCaster& RayCaster::operator=(RayCaster&&) noexcept = default;

void RayCaster::set_time(double t) {
  Impl& I = *impl_;
  I.time = t;
  if (I.mover_geoms.empty()) return;
  for (std::size_t m = 0; m < I.mover_geoms.size(); ++m) {
    const Eigen::Isometry3d T = I.world->mover_pose(m, t);
    set_transform(I.mover_geoms[m], T);
    rtcCommitGeometry(I.mover_geoms[m]);
    I.mover_rotation[m] = T.linear().cast<float>();
  }
  rtcCommitScene(I.top);
}

double RayCaster::time() const { return impl_->time; }
const World& RayCaster::world() const { return *impl_->world; }

void RayCaster::cast(const Eigen::Vector3f* origins, const Eigen::Vector3f* dirs, std::size_t n, float max_range,
                     Hit* out) const {
  const Impl& I = *impl_;
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  // A LiDAR column fans out over 90° with alternating beam azimuth offsets:
  // measured on the campus scene, the incoherent stream beats 16-wide packets
  // by ~1.6x (bench_sim, BENCHMARKS.md).
  ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
  RTCRayHit rh[kStream];
  for (std::size_t base = 0; base < n; base += kStream) {
    const std::size_t m = std::min<std::size_t>(kStream, n - base);
    for (std::size_t k = 0; k < m; ++k) {
      const Eigen::Vector3f& o = origins[base + k];
      const Eigen::Vector3f& d = dirs[base + k];
      RTCRayHit& r = rh[k];
      r.ray.org_x = o.x();
      r.ray.org_y = o.y();
      r.ray.org_z = o.z();
      r.ray.dir_x = d.x();
      r.ray.dir_y = d.y();
      r.ray.dir_z = d.z();
      r.ray.tnear = 0.0f;
      r.ray.tfar = max_range;
      r.ray.time = 0.0f;
      r.ray.mask = 0xffffffffu;
      r.ray.id = static_cast<unsigned>(k);
      r.ray.flags = 0;
      r.hit.geomID = RTC_INVALID_GEOMETRY_ID;
      r.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    }
    rtcIntersect1M(I.top, &ctx, rh, static_cast<unsigned>(m), sizeof(RTCRayHit));
    for (std::size_t k = 0; k < m; ++k) {
      Hit& h = out[base + k];
      h = Hit{};
      const RTCRayHit& r = rh[k];
      if (r.hit.geomID == RTC_INVALID_GEOMETRY_ID) continue;
      h.hit = true;
      h.range = r.ray.tfar;
      const Eigen::Vector3f& d = dirs[base + k];
      I.decode(r.hit.instID[0], r.hit.geomID, r.hit.primID, r.hit.Ng_x, r.hit.Ng_y, r.hit.Ng_z, d.x(), d.y(), d.z(), &h);
    }
  }
}

RayCaster::Hit RayCaster::cast(const Eigen::Vector3f& origin, const Eigen::Vector3f& dir, float max_range) const {
  Hit h;
  cast(&origin, &dir, 1, max_range, &h);  // the batched path with one ray: one ray set-up and hit decoding
  return h;
}

RayCaster::SkyView RayCaster::sky_view(const Eigen::Vector3d& antenna_map, double min_elevation_deg, int n_rays,
                                       double max_range_m) const {
  SkyView view;
  if (n_rays <= 0) return view;
  const double z0 = std::sin(min_elevation_deg * std::numbers::pi / 180.0);
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  const std::size_t n = static_cast<std::size_t>(n_rays);
  std::vector<Eigen::Vector3f> o(n, antenna_map.cast<float>()), d(n);
  for (std::size_t k = 0; k < n; ++k) {
    // Uniform in z on the cap = uniform in solid angle (Archimedes).
    const double z = z0 + (1.0 - z0) * (static_cast<double>(k) + 0.5) / static_cast<double>(n);
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double phi = golden * static_cast<double>(k);
    d[k] = Eigen::Vector3f(static_cast<float>(r * std::cos(phi)), static_cast<float>(r * std::sin(phi)),
                           static_cast<float>(z));
  }
  std::vector<Hit> hits(n);
  cast(o.data(), d.data(), n, static_cast<float>(max_range_m), hits.data());
  std::size_t blocked = 0;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < n; ++k)
    if (hits[k].hit) {
      ++blocked;
      sum += d[k].cast<double>();
    }
  view.blocked_fraction = static_cast<double>(blocked) / static_cast<double>(n);
  if (sum.norm() > 0) view.blocked_direction = sum.normalized();
  return view;
}

double RayCaster::sky_blocked_fraction(const Eigen::Vector3d& antenna_map, double min_elevation_deg, int n_rays,
                                       double max_range_m) const {
  return sky_view(antenna_map, min_elevation_deg, n_rays, max_range_m).blocked_fraction;
}

double RayCaster::ground_height(double x, double y) const { return impl_->world->ground.height(x, y); }

double RayCaster::surface_height(double x, double y, double z_from) const {
  const Hit h = cast(Eigen::Vector3f(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z_from)),
                     -Eigen::Vector3f::UnitZ(), std::numeric_limits<float>::infinity());
  if (!h.hit) return ground_height(x, y);
  return z_from - h.range;
}

namespace {
struct PointQueryData {
  const World* world;
  unsigned mesh_geom, ground_geom;
  Eigen::Vector3f p;
};

bool point_query(RTCPointQueryFunctionArguments* args) {
  const auto* q = static_cast<const PointQueryData*>(args->userPtr);
  const unsigned prim = args->primID;
  float d = std::numeric_limits<float>::infinity();
  if (args->geomID == q->mesh_geom) {
    const Mesh& m = q->world->mesh;
    const Eigen::Vector3i& t = m.triangles[prim];
    const Eigen::Vector3f c = closest_on_triangle(q->p, m.vertices[static_cast<std::size_t>(t[0])],
                                                  m.vertices[static_cast<std::size_t>(t[1])],
                                                  m.vertices[static_cast<std::size_t>(t[2])]);
    d = (c - q->p).norm();
  } else if (args->geomID == q->ground_geom) {
    const TerrainGrid& G = q->world->ground;
    const int ix = static_cast<int>(prim % static_cast<unsigned>(G.nx - 1));
    const int iy = static_cast<int>(prim / static_cast<unsigned>(G.nx - 1));
    auto vtx = [&](int x, int y) {
      return Eigen::Vector3f(static_cast<float>(G.x0 + x * G.cell), static_cast<float>(G.y0 + y * G.cell), G.at(x, y));
    };
    const Eigen::Vector3f v00 = vtx(ix, iy), v10 = vtx(ix + 1, iy), v11 = vtx(ix + 1, iy + 1), v01 = vtx(ix, iy + 1);
    d = std::min((closest_on_triangle(q->p, v00, v10, v11) - q->p).norm(),
                 (closest_on_triangle(q->p, v00, v11, v01) - q->p).norm());
  }
  if (d < args->query->radius) {
    args->query->radius = d;
    return true;
  }
  return false;
}
}  // namespace

double RayCaster::clearance(const Eigen::Vector3d& p, double max_distance_m) const {
  const Impl& I = *impl_;
  PointQueryData data{I.world, I.mesh_geom, I.ground_geom, p.cast<float>()};
  RTCPointQuery q;
  q.x = data.p.x();
  q.y = data.p.y();
  q.z = data.p.z();
  q.time = 0.0f;
  q.radius = static_cast<float>(max_distance_m);
  RTCPointQueryContext ctx;
  rtcInitPointQueryContext(&ctx);
  rtcPointQuery(I.static_scene, &q, &ctx, point_query, &data);
  return std::min<double>(q.radius, max_distance_m);
}

}  // namespace georeg::sim
