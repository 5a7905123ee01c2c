// Whole-robot kinematics on the full tree: world poses of bodies and feet,
// spatial Jacobians of the feet and their acceleration bias.
//
// Configuration (theta_IB, r_IB, q) and velocity qd = (omega_IB_B; v_IB_B; qd_joints)
// as in notation.md. Jacobians have 6 rows (angular; linear) expressed in I,
// with the linear rows giving the velocity of the foot *point* (reference
// point = the foot), and nv = 6 + num_joints columns.
// The bias is the classical acceleration bias: for the foot point,
//   (omegad_IF_I; a_F_I) = J qdd + Jdot_qd,   a_F_I = d^2/dt^2 r_IF.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "vertebra/model/robot_model.h"
#include "vertebra/model/tree_data.h"

namespace vertebra {

struct KinematicsData {
  explicit KinematicsData(const RobotModel& model)
      : tree(model.full_tree()), q(model.num_joints()) {}
  TreeData tree;
  Eigen::VectorXd q;
  Mat3 R_IB = Mat3::Identity();
  Vec3 r_IB = Vec3::Zero();
};

// Positions of every full-tree body. q is the full joint vector [rad]/[m].
void CalcForwardKinematics(const RobotModel& model, const Vec3& theta_IB, const Vec3& r_IB,
                           const Eigen::Ref<const Eigen::VectorXd>& q, KinematicsData* data);

// World pose X_IS of full-tree body `body`. Requires CalcForwardKinematics.
Eigen::Isometry3d BodyPose(const KinematicsData& data, int body);

// World position r_IF [m] of a foot. Requires CalcForwardKinematics.
Vec3 FootPosition(const RobotModel& model, const KinematicsData& data, int foot);

// Foot position relative to the base, in B: r_BF_B [m].
Vec3 FootPositionInBase(const RobotModel& model, const KinematicsData& data, int foot);

// 6 x nv spatial Jacobian of the foot point (see above). J must be pre-sized.
void CalcFootJacobian(const RobotModel& model, const KinematicsData& data, int foot,
                      Eigen::Ref<Eigen::MatrixXd> J);

// Classical acceleration bias Jdot * qd of the foot point (angular; linear) in I.
// qd has size nv. Uses data.tree.V and A as scratch.
Vec6 CalcFootJacobianDotTimesV(const RobotModel& model, KinematicsData* data, int foot,
                               const Eigen::Ref<const Eigen::VectorXd>& qd);

}  // namespace vertebra
