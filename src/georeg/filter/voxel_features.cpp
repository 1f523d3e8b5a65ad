#include "georeg/filter/voxel_features.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <Eigen/Eigenvalues>
#include <array>
#include <cmath>

namespace georeg::filter {

namespace {
// First and second moments of a set of points: n, sum p, sum p p^T (upper).
struct Moments {
  double n = 0;
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
  std::array<double, 6> ss{};  // xx xy xz yy yz zz
  void add(const Eigen::Vector3d& p) {
    n += 1;
    s += p;
    ss[0] += p.x() * p.x();
    ss[1] += p.x() * p.y();
    ss[2] += p.x() * p.z();
    ss[3] += p.y() * p.y();
    ss[4] += p.y() * p.z();
    ss[5] += p.z() * p.z();
  }
  void add(const Moments& o) {
    n += o.n;
    s += o.s;
    for (int k = 0; k < 6; ++k) ss[static_cast<std::size_t>(k)] += o.ss[static_cast<std::size_t>(k)];
  }
};
}  // namespace

VoxelFeatures compute_voxel_features(const std::vector<Eigen::Vector3f>& points,
                                     const std::vector<std::uint8_t>& valid, const GeometricConfig& config,
                                     std::size_t* out_of_range) {
  VoxelFeatures vf;
  vf.voxel_size_m = static_cast<float>(config.voxel_size_m);
  const float inv = 1.f / vf.voxel_size_m;
  vf.hash = VoxelHash(points.size() / 4);
  vf.point_voxel.assign(points.size(), VoxelHash::kNone);
  std::vector<Moments> own;
  std::vector<Eigen::Vector3i> coords;
  std::size_t skipped = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!valid[i]) continue;
    const Eigen::Vector3i c = voxel_coord(points[i], inv);
    if (!voxel_coord_in_range(c)) {
      ++skipped;
      continue;
    }
    const std::int32_t v = vf.hash.insert(voxel_key(c));
    if (static_cast<std::size_t>(v) == own.size()) {
      own.emplace_back();
      coords.push_back(c);
    }
    vf.point_voxel[i] = v;
    // Moments relative to the voxel corner keep the sums small (map-frame clouds).
    own[static_cast<std::size_t>(v)].add((points[i] - c.cast<float>() * vf.voxel_size_m).cast<double>());
  }
  if (out_of_range) *out_of_range = skipped;

  const std::size_t nv = own.size();
  vf.voxels.resize(nv);
  const int r = config.neighbourhood_voxels;
  const double max_thick2 = config.max_thickness_m * config.max_thickness_m;
  const double max_ratio2 = config.max_thickness_ratio * config.max_thickness_ratio;
  const double min_width2 = config.min_width_ratio * config.min_width_ratio;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nv, 256), [&](const tbb::blocked_range<std::size_t>& range) {
    for (std::size_t v = range.begin(); v != range.end(); ++v) {
      Voxel& vx = vf.voxels[v];
      vx.coord = coords[v];
      vx.points = static_cast<std::int32_t>(own[v].n);
      const Eigen::Vector3d corner = coords[v].cast<double>() * vf.voxel_size_m;
      vx.mean = (corner + own[v].s / own[v].n).cast<float>();
      // Neighbourhood moments, shifted to this voxel's corner.
      Moments m;
      for (int dx = -r; dx <= r; ++dx)
        for (int dy = -r; dy <= r; ++dy)
          for (int dz = -r; dz <= r; ++dz) {
            const Eigen::Vector3i d(dx, dy, dz);
            const Eigen::Vector3i c = coords[v] + d;
            if (!voxel_coord_in_range(c)) continue;
            const std::int32_t j = vf.hash.find(voxel_key(c));
            if (j == VoxelHash::kNone) continue;
            const Moments& o = own[static_cast<std::size_t>(j)];
            if (d.isZero()) {
              m.add(o);
              continue;
            }
            // Shift o's moments by t = offset of its corner: p' = p + t.
            const Eigen::Vector3d t = d.cast<double>() * vf.voxel_size_m;
            Moments sh = o;
            sh.s = o.s + o.n * t;
            sh.ss[0] = o.ss[0] + 2 * t.x() * o.s.x() + o.n * t.x() * t.x();
            sh.ss[1] = o.ss[1] + t.x() * o.s.y() + t.y() * o.s.x() + o.n * t.x() * t.y();
            sh.ss[2] = o.ss[2] + t.x() * o.s.z() + t.z() * o.s.x() + o.n * t.x() * t.z();
            sh.ss[3] = o.ss[3] + 2 * t.y() * o.s.y() + o.n * t.y() * t.y();
            sh.ss[4] = o.ss[4] + t.y() * o.s.z() + t.z() * o.s.y() + o.n * t.y() * t.z();
            sh.ss[5] = o.ss[5] + 2 * t.z() * o.s.z() + o.n * t.z() * t.z();
            m.add(sh);
          }
      vx.neighbourhood_points = static_cast<std::int32_t>(m.n);
      if (m.n < config.min_neighbourhood_points) continue;
      const Eigen::Vector3d mu = m.s / m.n;
      Eigen::Matrix3d C;
      C(0, 0) = m.ss[0] / m.n - mu.x() * mu.x();
      C(0, 1) = C(1, 0) = m.ss[1] / m.n - mu.x() * mu.y();
      C(0, 2) = C(2, 0) = m.ss[2] / m.n - mu.x() * mu.z();
      C(1, 1) = m.ss[3] / m.n - mu.y() * mu.y();
      C(1, 2) = C(2, 1) = m.ss[4] / m.n - mu.y() * mu.z();
      C(2, 2) = m.ss[5] / m.n - mu.z() * mu.z();
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
      es.computeDirect(C);
      const Eigen::Vector3d l = es.eigenvalues().cwiseMax(0.0);  // ascending
      Eigen::Vector3d n = es.eigenvectors().col(0);
      if (n.z() < 0) n = -n;
      vx.normal = n.cast<float>();
      vx.thickness_m = static_cast<float>(std::sqrt(l(0)));
      vx.thickness_ratio = l(1) > 0 ? static_cast<float>(std::sqrt(l(0) / l(1))) : 1.f;
      vx.width_ratio = l(2) > 0 ? static_cast<float>(std::sqrt(l(1) / l(2))) : 0.f;
      vx.planar = l(0) <= max_thick2 && l(0) <= max_ratio2 * l(1) && l(1) >= min_width2 * l(2) && l(2) > 0;
    }
  });
  return vf;
}

}  // namespace georeg::filter
