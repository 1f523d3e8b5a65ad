#include "georeg/odometry/scan_preparation.h"

#include <cmath>

namespace georeg::odometry {

PreparationStats prepare_scan(sensors::PointCloud& cloud, const ScanPreparationConfig& c) {
  cloud.check_consistent();
  PreparationStats st;
  st.input = cloud.size();
  const double rmin2 = c.min_range_m * c.min_range_m;
  const double rmax2 = c.max_range_m > 0.0 ? c.max_range_m * c.max_range_m : INFINITY;
  const bool t = cloud.has_time(), r = cloud.has_ring(), in = cloud.has_intensity(), l = cloud.has_label();
  std::size_t w = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3f& p = cloud.xyz[i];
    if (!p.allFinite() || (t && !std::isfinite(cloud.time_s[i]))) {
      ++st.non_finite;
      continue;
    }
    const double d2 = static_cast<double>(p.squaredNorm());
    if (d2 < rmin2 || d2 > rmax2) {
      ++st.out_of_range;
      continue;
    }
    if (w != i) {
      cloud.xyz[w] = p;
      if (t) cloud.time_s[w] = cloud.time_s[i];
      if (r) cloud.ring[w] = cloud.ring[i];
      if (in) cloud.intensity[w] = cloud.intensity[i];
      if (l) cloud.label[w] = cloud.label[i];
    }
    ++w;
  }
  cloud.xyz.resize(w);
  if (t) cloud.time_s.resize(w);
  if (r) cloud.ring.resize(w);
  if (in) cloud.intensity.resize(w);
  if (l) cloud.label.resize(w);
  st.kept = w;
  return st;
}

}  // namespace georeg::odometry
