#include "georeg/filter/voxel_features.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <Eigen/Eigenvalues>
#include <array>
#include <cmath>

namespace georeg::filter {

void Moments::add(const Eigen::Vector3d& p) {
  n += 1;
  s += p;
  ss[0] += p.x() * p.x();
  ss[1] += p.x() * p.y();
  ss[2] += p.x() * p.z();
  ss[3] += p.y() * p.y();
  ss[4] += p.y() * p.z();
  ss[5] += p.z() * p.z();
}

void Moments::add(const Moments& o) {
  n += o.n;
  s += o.s;
  for (std::size_t k = 0; k < 6; ++k) ss[k] += o.ss[k];
}

Eigen::Matrix3d Moments::covariance() const {
  const Eigen::Vector3d mu = s / n;
  Eigen::Matrix3d C;
  C(0, 0) = ss[0] / n - mu.x() * mu.x();
  C(0, 1) = C(1, 0) = ss[1] / n - mu.x() * mu.y();
  C(0, 2) = C(2, 0) = ss[2] / n - mu.x() * mu.z();
  C(1, 1) = ss[3] / n - mu.y() * mu.y();
  C(1, 2) = C(2, 1) = ss[4] / n - mu.y() * mu.z();
  C(2, 2) = ss[5] / n - mu.z() * mu.z();
  return C;
}

VoxelFeatures compute_voxel_features(const std::vector<Eigen::Vector3f>& points,
                                     const std::vector<std::uint8_t>& valid, const GeometricConfig& config,
                                     std::size_t* out_of_range) {
  VoxelFeatures vf;
  vf.voxel_size_m = static_cast<float>(config.voxel_size_m);
  const float inv = 1.f / vf.voxel_size_m;
  // A scan has about one voxel per 2-5 points; the hash grows when needed.
  vf.hash = VoxelHash(points.size() / 2);
  vf.point_voxel.assign(points.size(), VoxelHash::kNone);
  std::vector<Voxel>& vox = vf.voxels;
  vox.reserve(points.size() / 2);
  std::size_t skipped = 0;
  Eigen::Vector3d ref = Eigen::Vector3d::Zero();
  bool have_ref = false;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!valid[i]) continue;
    // Range check in float before the integer cast (a huge finite coordinate
    // would overflow int).
    const Eigen::Array3f f = (points[i] * inv).array().floor();
    if (!((f >= -static_cast<float>(kVoxelKeyBias)).all() && (f < static_cast<float>(kVoxelKeyBias)).all())) {
      ++skipped;
      continue;
    }
    const Eigen::Vector3i c = f.cast<int>().matrix();
    if (!have_ref) {
      ref = points[i].cast<double>();
      have_ref = true;
    }
    const std::int32_t v = vf.hash.insert(voxel_key(c));
    if (static_cast<std::size_t>(v) == vox.size()) {
      vox.emplace_back();
      vox.back().coord = c;
    }
    vf.point_voxel[i] = v;
    vox[static_cast<std::size_t>(v)].moments.add(points[i].cast<double>() - ref);
  }
  if (out_of_range) *out_of_range = skipped;
  vf.reference = ref;

  const std::size_t nv = vox.size();
  vf.block.assign(nv * VoxelFeatures::kNeighbours, VoxelHash::kNone);
  const int r = config.neighbourhood_voxels;
  const double max_thick2 = config.max_thickness_m * config.max_thickness_m;
  const double max_ratio2 = config.max_thickness_ratio * config.max_thickness_ratio;
  const double min_width2 = config.min_width_ratio * config.min_width_ratio;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nv, 256), [&](const tbb::blocked_range<std::size_t>& range) {
    for (std::size_t v = range.begin(); v != range.end(); ++v) {
      Voxel& vx = vf.voxels[v];
      vx.points = static_cast<std::int32_t>(vx.moments.n);
      vx.mean = (ref + vx.moments.s / vx.moments.n).cast<float>();
      std::int32_t* b = vf.block.data() + v * VoxelFeatures::kNeighbours;
      int k = 0;
      for (int dx = -1; dx <= 1; ++dx)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dz = -1; dz <= 1; ++dz, ++k) {
            const Eigen::Vector3i c = vx.coord + Eigen::Vector3i(dx, dy, dz);
            if (voxel_coord_in_range(c)) b[k] = vf.hash.find(voxel_key(c));
          }
    }
  });
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nv, 256), [&](const tbb::blocked_range<std::size_t>& range) {
    for (std::size_t v = range.begin(); v != range.end(); ++v) {
      Voxel& vx = vf.voxels[v];
      Moments m;
      for_each_neighbour(vf, v, r, [&](std::size_t j) { m.add(vox[j].moments); });
      vx.neighbourhood_points = static_cast<std::int32_t>(m.n);
      if (m.n < config.min_neighbourhood_points) continue;
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
      es.computeDirect(m.covariance());
      const Eigen::Vector3d l = es.eigenvalues().cwiseMax(0.0);  // ascending
      Eigen::Vector3d n = es.eigenvectors().col(0);
      if (n.z() < 0) n = -n;
      vx.normal = n.cast<float>();
      vx.thickness_m = static_cast<float>(std::sqrt(l(0)));
      vx.thickness_ratio = l(1) > 0 ? static_cast<float>(std::sqrt(l(0) / l(1))) : 1.f;
      vx.width_ratio = l(2) > 0 ? static_cast<float>(std::sqrt(l(1) / l(2))) : 0.f;
      vx.planar = l(0) <= max_thick2 && l(0) <= max_ratio2 * l(1) && l(1) >= min_width2 * l(2) && l(2) > 0;
      if (vx.planar || vx.moments.n < config.min_voxel_points) continue;
      // Second, finer scale: the voxel's own points. Near an edge or corner the
      // block spans both faces while the voxel itself may lie on one of them.
      es.computeDirect(vx.moments.covariance());
      const Eigen::Vector3d lo = es.eigenvalues().cwiseMax(0.0);
      if (lo(0) <= max_thick2 && lo(0) <= max_ratio2 * lo(1) && lo(1) >= min_width2 * lo(2) && lo(2) > 0) {
        Eigen::Vector3d no = es.eigenvectors().col(0);
        if (no.z() < 0) no = -no;
        vx.normal = no.cast<float>();
        vx.thickness_m = static_cast<float>(std::sqrt(lo(0)));
        vx.thickness_ratio = lo(1) > 0 ? static_cast<float>(std::sqrt(lo(0) / lo(1))) : 1.f;
        vx.width_ratio = static_cast<float>(std::sqrt(lo(1) / lo(2)));
        vx.planar = true;
      }
    }
  });
  return vf;
}

}  // namespace georeg::filter
