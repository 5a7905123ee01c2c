// Motion of every TRBD torso segment S (pose X_IS, twist V_IS_S and its rate
// A_IS_S, see SegmentMotion in differential_ik.h) from the planner's base
// variables and the torso joint trajectory, for RobotIk::CalcLegJointRates.
//
// Base twist and acceleration follow notation.md and CalcDynamicsResidual:
//   omega_IB_B = E_B(theta) thetad,      omegad_IB_B = E_B thetadd + (d/dt E_B) thetad,
//   v_IB_B     = R_IB^T rd_IB,           d/dt v_IB_B = R_IB^T rdd_IB - omega_IB_B x v_IB_B.
// The segments then follow the recursion of base_wrench.cpp in B coordinates
// (Plücker at B's origin): V_S = V_parent + S qd,
// A_S = A_parent + S qdd + V_S x (S qd), and are re-expressed in S. Because S is
// a body frame, the components of A_IS_S are exactly d/dt of those of V_IS_S.
#pragma once

#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "vertebra/common/spatial.h"
#include "vertebra/common/status.h"
#include "vertebra/ik/differential_ik.h"
#include "vertebra/model/rigid_body_tree.h"
#include "vertebra/model/tree_data.h"

namespace vertebra {

// Base pose r_IB [m], theta_IB (ZYX roll, pitch, yaw [rad]) and their first and
// second time derivatives, as the planner's splines give them.
struct BaseState {
  Vec3 r = Vec3::Zero(), r_d = Vec3::Zero(), r_dd = Vec3::Zero();
  Vec3 theta = Vec3::Zero(), theta_d = Vec3::Zero(), theta_dd = Vec3::Zero();
};

// Base twist (omega_IB_B; v_IB_B) and spatial acceleration (omegad_IB_B;
// d/dt v_IB_B), both in B (notation.md).
void CalcBaseTwistAndAcceleration(const BaseState& base, Mat3* R_IB, Vec6* V_IB_B, Vec6* A_IB_B);

// Workspace for one tree (normally RobotModel::trbd_tree(); any tree works:
// one SegmentMotion per body). Allocates in the constructor only.
class SegmentMotionCalculator {
 public:
  explicit SegmentMotionCalculator(const RigidBodyTree& tree);

  int num_segments() const { return tree_->num_bodies(); }

  // q, qd, qdd: the tree's joint positions [rad or m], rates and accelerations
  // (size tree.num_joints()). Fills segments() and X_BS(). InvalidArgument on
  // wrong sizes or non-finite input. No allocation.
  Status Calc(const BaseState& base, const Eigen::Ref<const Eigen::VectorXd>& q,
              const Eigen::Ref<const Eigen::VectorXd>& qd,
              const Eigen::Ref<const Eigen::VectorXd>& qdd);

  // One entry per tree body (0 = base): X_IS, V_IS_S, A_IS_S.
  const std::vector<SegmentMotion>& segments() const { return segments_; }
  // Poses relative to the base (for RobotIk::CalcLegJointPositions).
  const std::vector<Eigen::Isometry3d>& X_BS() const { return X_BS_; }
  // Twist and spatial acceleration of each body in B coordinates at B's origin.
  const std::vector<Vec6>& V_B() const { return V_; }
  const std::vector<Vec6>& A_B() const { return A_; }

 private:
  const RigidBodyTree* tree_;
  TreeData data_;
  std::vector<Vec6> V_, A_;
  std::vector<SegmentMotion> segments_;
  std::vector<Eigen::Isometry3d> X_BS_;
};

}  // namespace vertebra
