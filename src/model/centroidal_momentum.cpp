#include "vertebra/model/centroidal_momentum.h"

namespace vertebra {

void CalcCentroidalMomentumMatrix(const RigidBodyTree& tree, TreeData* d, const Mat3& R_IB,
                                  const Vec3& omega_IB_B, Eigen::Ref<Eigen::MatrixXd> A_G,
                                  Eigen::Ref<Eigen::MatrixXd> Ad_G) {
  const int n = tree.num_bodies();
  // d/dt of each body's inertia B components from its motion relative to B.
  for (int s = 0; s < n; ++s) {
    const Vec6& V = d->V_rel[s];
    d->I_dot_sub[s] = CrossForce(V) * d->I[s] - d->I[s] * CrossMotion(V);
  }
  for (int s = n - 1; s > 0; --s) d->I_dot_sub[tree.body(s).parent] += d->I_dot_sub[s];

  // A_B and its derivative, column by column, before the shift and rotation.
  A_G.leftCols<6>() = d->I_sub[0];
  Ad_G.leftCols<6>() = d->I_dot_sub[0];
  for (int s = 1; s < n; ++s) {
    const int col = 6 + tree.body(s).joint.q_index;
    A_G.col(col) = d->I_sub[s] * d->S[s];
    Ad_G.col(col) = d->I_dot_sub[s] * d->S[s] + d->I_sub[s] * d->S_dot[s];
  }

  const Mat3 cx = Skew(d->com_total);
  const Mat3 cdx = Skew(d->com_total_dot);
  const Mat3 wx = Skew(omega_IB_B);
  for (int c = 0; c < tree.nv(); ++c) {
    const Vec3 a_k = A_G.col(c).head<3>(), a_l = A_G.col(c).tail<3>();
    const Vec3 ad_k = Ad_G.col(c).head<3>(), ad_l = Ad_G.col(c).tail<3>();
    const Vec3 x_k = a_k - cx * a_l;  // X*_CB a
    const Vec3 xd_k = ad_k - cx * ad_l - cdx * a_l;
    Ad_G.col(c).head<3>() = R_IB * (wx * x_k + xd_k);
    Ad_G.col(c).tail<3>() = R_IB * (wx * a_l + ad_l);
    A_G.col(c).head<3>() = R_IB * x_k;
    A_G.col(c).tail<3>() = R_IB * a_l;
  }
}

}  // namespace vertebra
