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

#include <vector>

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

// Joint torques: the non-base rows of the same inverse dynamics. For joint j
// with body c_j below it and sub(c_j) the bodies it carries,
//
//   tau_j = S_j^T sum_{s in sub(c_j)} ( I_s A_s + V_s x* I_s V_s - W_s )   [N m or N]
//
// W_s the external wrench on body s (B coordinates about B's origin; e.g. the
// contact forces of the legs on that segment). tau_j is what the actuator of
// joint j applies to its child. Derivatives (analytic, same rules as above):
//  - d/dq_k: every body s in sub(c_j) and sub(c_k) turns about S_k (dV, dA, dI
//    of CalcBaseWrench's derivation), and S_j itself turns, dS_j = S_k x S_j,
//    when c_k is a strict ancestor of c_j;
//  - d/dqd_k: dV_s = S_k, dA_s = S_k x V_s - 2 S_k x V_ck;  d/dqdd_k: dA_s = S_k;
//  - d/dV_B: dV_s = 1, dA_s = d x V_rel_s, so per body
//    -I_s [V_rel_s]x + [V_s]x* I_s + J(I_s V_s) with J(f) d = d x* f;
//  - d/dA0: I_sub(c_j);  d/dW_s = -S_j^T for s in sub(c_j).
struct JointTorqueDerivatives {
  explicit JointTorqueDerivatives(int num_joints)
      : d_V(num_joints, 6), d_A(num_joints, 6), d_q(num_joints, num_joints), d_qd(num_joints, num_joints),
        d_qdd(num_joints, num_joints) {}
  Eigen::Matrix<double, Eigen::Dynamic, 6> d_V, d_A;
  Eigen::MatrixXd d_q, d_qd, d_qdd;  // d tau_j / d x_k in row j, column k
};

// Requires CalcBaseWrench on the same data with the same inputs (it fills V, A,
// IV). W: external wrench per body (size tree.num_bodies()), or null for none.
// tau: size tree.num_joints(). `derivatives` may be null. No allocation.
void CalcJointTorques(const RigidBodyTree& tree, const TreeData& data, const Vec6& V_B,
                      const std::vector<Vec6>* W, Eigen::Ref<Eigen::VectorXd> tau,
                      JointTorqueDerivatives* derivatives);

}  // namespace vertebra
