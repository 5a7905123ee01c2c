// Newton-Euler wrench that the base must receive for a given motion of the
// tree, summed over bodies (the base rows of the floating-base inverse
// dynamics), in B coordinates about B's origin:
//
//   G = sum_S ( I_S A_S + V_S x* I_S V_S )                 [N m; N]
//
// V_S is the twist of body S relative to I and A_S its spatial acceleration,
// both in B. Gravity enters through the base acceleration A0 (the usual
// "accelerate the base upwards by g" construction), so G = 0 exactly when the
// external contact wrench is zero and the motion is free flight; in general
// G equals the external contact wrench. Derivatives are analytic: d/dq_j uses
// the screw S_j moving the subtree below joint j, d/dqd_j and d/dqdd_j follow
// from the recursions for V and A.
#pragma once

#include <Eigen/Core>

#include "vertebra/model/rigid_body_tree.h"
#include "vertebra/model/tree_data.h"

namespace vertebra {

struct BaseWrenchDerivatives {
  explicit BaseWrenchDerivatives(int num_joints)
      : d_q(6, num_joints), d_qd(6, num_joints), d_qdd(6, num_joints) {}
  Mat6 d_V;   // dG / dV_B
  Mat6 d_A;   // dG / dA0
  Eigen::Matrix<double, 6, Eigen::Dynamic> d_q, d_qd, d_qdd;
};

// Requires CalcTreePositions. V_B = (omega_IB_B; v_IB_B) [rad/s; m/s],
// A0 = (omegad_IB_B; d/dt v_IB_B - R_IB^T g_I) [rad/s^2; m/s^2], joint rates
// qd and accelerations qdd (size tree.num_joints()). Writes data->V, A, IV.
// `derivatives` may be null.
Vec6 CalcBaseWrench(const RigidBodyTree& tree, TreeData* data, const Vec6& V_B, const Vec6& A0,
                    const Eigen::Ref<const Eigen::VectorXd>& qd,
                    const Eigen::Ref<const Eigen::VectorXd>& qdd,
                    BaseWrenchDerivatives* derivatives);

}  // namespace vertebra
