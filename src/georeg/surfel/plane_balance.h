#pragma once
// Plane balancing of the pairs of one registration step (beyond MARS; used by
// the grid search against the model, [P] III-C).
//
// A georeferenced model's facades each sit off the real wall by their own
// error (decimetres for LoD2). Least squares over surfel pairs weighs every
// facade by the area the LiDAR saw of it, so a local map dominated by one
// near facade inherits that facade's error. Balancing groups the pairs by
// the model plane they observe — planar model surfels (λ0 ≤ planar_ratio·λ1)
// binned by normal direction and by the plane's offset n·μ — and scales a
// group of total weight N by (N̄ / N)^α (N̄ the mean over groups), so that
// with α = 1 every plane counts the same and the pose averages over planes,
// not over square metres. The total weight is unchanged; non-planar pairs keep
// their weight. α = 0: off.
#include <vector>

#include "georeg/surfel/association.h"
#include "georeg/surfel/surfel_map.h"

namespace georeg::surfel {

struct PlaneBalanceConfig {
  double exponent = 0.0;        ///< α: 0 = off, 1 = every model plane weighs the same
  double normal_bin_deg = 10.0; ///< planes whose normals differ by less than ~this share a bin [deg]
  double offset_bin_m = 1.0;    ///< ... and whose offsets n·μ differ by less than ~this [m]
  double planar_ratio = 0.1;    ///< a model surfel is planar when λ0 ≤ ratio · λ1
};

template <class V>
void describe(V& v, PlaneBalanceConfig& c) {
  v.field("exponent", c.exponent,
          "alpha: pairs observing one model plane are scaled by (mean plane weight / this plane's weight)^alpha "
          "(1: every plane counts the same, 0: off, plain least squares over pairs)")
      .range(0.0, 2.0);
  v.field("normal_bin_deg", c.normal_bin_deg, "normal direction bin of a model plane [deg]").range(0.1, 90.0);
  v.field("offset_bin_m", c.offset_bin_m, "offset (n . mu) bin of a model plane [m]").range(1e-3, 1e3);
  v.field("planar_ratio", c.planar_ratio, "a model surfel is planar when lambda0 <= ratio * lambda1")
      .range(0.0, 1.0);
}

/// The plane bin of a model surfel, or −1 when it is not planar. Normals are
/// taken up to sign (steep planes: azimuth in [0°, 180°); flat ones: n_z > 0).
long long plane_bin(const Surfel& m, const PlaneBalanceConfig& c);

/// Scales the weights of `assoc` (pairs into `model_surfels`) as described above.
void balance_planes(std::vector<Association>& assoc, const std::vector<Surfel>& model_surfels,
                    const PlaneBalanceConfig& c);

}  // namespace georeg::surfel
