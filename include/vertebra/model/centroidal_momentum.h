// Centroidal momentum matrix of a tree (Sections 3-4-2 and 3-5-1).
//
//   h_G = A_G(q) qd,   hd_G = A_G qdd + Ad_G qd,
//   A_G = Rbar(theta) X*_CB(r_BG) A_B(q)                       (Eq. 3-23, 3-25)
//
// with A_B the spatial momentum about B's origin in B coordinates, X*_CB the
// shift of the moment reference point to the CoM, and Rbar = diag(R_IB, R_IB).
// Rows are (k_G; l_G) [N m s; N s], columns follow qd = (omega_IB_B; v_IB_B; qd_joints).
// Ad_G is the total time derivative dA_G/dt along (omega_IB_B, qd_joints).
#pragma once

#include <Eigen/Core>

#include "vertebra/model/rigid_body_tree.h"
#include "vertebra/model/tree_data.h"

namespace vertebra {

// Requires CalcTreePositions and CalcTreeVelocities on `data`. A_G and Ad_G
// must be 6 x tree.nv(); `data` scratch (I_dot_sub) is overwritten.
void CalcCentroidalMomentumMatrix(const RigidBodyTree& tree, TreeData* data, const Mat3& R_IB,
                                  const Vec3& omega_IB_B, Eigen::Ref<Eigen::MatrixXd> A_G,
                                  Eigen::Ref<Eigen::MatrixXd> Ad_G);

}  // namespace vertebra
