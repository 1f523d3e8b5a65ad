#include "georeg/graph/inputs.h"

namespace georeg::graph {

AbsolutePoseInput absolute_from_refinement(double t, const geometry::SE3d& T_ref, const geometry::SE3d& T_odom_body,
                                           const Matrix6d& registration_information) {
  AbsolutePoseInput a;
  a.t = t;
  a.T_map_body = T_ref * T_odom_body;
  // delta_body = Ad(T_odom_body^-1) delta_ref  =>  H_body = A^-T H A^-1, A^-1 = Ad(T_odom_body).
  const Matrix6d A_inv = T_odom_body.adjoint();
  a.information = A_inv.transpose() * registration_information * A_inv;
  return a;
}

}  // namespace georeg::graph
