// Floating-base inverse dynamics of a whole RigidBodyTree (recursive
// Newton-Euler, Featherstone's RNEA) in base coordinates B about B's origin,
// with point contact forces as external forces:
//
//   forward:  V_0 = V_B,  A_0 = A0,
//             V_S = V_p + S_S qd_S,   A_S = A_p + S_S qdd_S + V_S x (S_S qd_S)
//   per body: F_S = I_S A_S + V_S x* I_S V_S - sum (wrenches of the external
//             forces acting on S)
//   backward: F_p += F_S  (children first),  tau_j = S_j . F_S  (S = body of joint j)
//
// tau_j [N m, or N for prismatic joints] is the generalized force the actuator
// of joint j must exert (positive along +q, URDF meaning of q kept by the
// tree's joint sign) so that the bodies below j move as given while the
// external forces act on them. Every body of the tree contributes its own
// inertia (for the full tree: every link, legs included). F_0 is the wrench
// that is still missing at the base (zero when the base motion A0 is the one
// the tree's own dynamics give for these forces; see base_wrench.h, whose G
// equals F_0 + the external wrench).
//
// Conventions (as base_wrench.h): V_B = (omega_IB_B [rad/s]; v_IB_B [m/s]),
// A0 = (omegad_IB_B [rad/s^2]; d/dt v_IB_B - R_IB^T g_I [m/s^2]); gravity
// enters through A0 ("accelerate the base upwards by g").
#pragma once

#include <vector>

#include <Eigen/Core>

#include "vertebra/common/spatial.h"
#include "vertebra/model/rigid_body_tree.h"
#include "vertebra/model/tree_data.h"

namespace vertebra {

// A point force on one body: applied at r_BP_B [m] (in B), force f_B [N] (in B).
struct PointForce {
  int body = 0;
  Vec3 r_BP_B = Vec3::Zero();
  Vec3 f_B = Vec3::Zero();
};

// Workspace for one tree; sized once, no allocation in CalcInverseDynamics.
struct InverseDynamicsData {
  explicit InverseDynamicsData(const RigidBodyTree& body_tree)
      : tree(body_tree), F(body_tree.num_bodies(), Vec6::Zero()) {}
  TreeData tree;         // positions (CalcTreePositions) and V, A scratch
  std::vector<Vec6> F;   // [N m; N] net wrench carried by the joint above each body, in B about B's origin
};

// Requires CalcTreePositions(tree, q, &data->tree). qd [rad/s], qdd [rad/s^2]
// (size tree.num_joints()); `forces` (count entries, may be null when 0) act
// on the bodies they name. Writes tau (size tree.num_joints()) and returns
// F_0, the base's residual wrench [N m; N] in B about B's origin.
Vec6 CalcInverseDynamics(const RigidBodyTree& tree, InverseDynamicsData* data, const Vec6& V_B,
                         const Vec6& A0, const Eigen::Ref<const Eigen::VectorXd>& qd,
                         const Eigen::Ref<const Eigen::VectorXd>& qdd, const PointForce* forces,
                         int count, Eigen::Ref<Eigen::VectorXd> tau);

}  // namespace vertebra
