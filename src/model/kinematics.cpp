#include "vertebra/model/kinematics.h"

#include "vertebra/common/euler.h"
#include "vertebra/model/tree_kinematics.h"

namespace vertebra {

void CalcForwardKinematics(const RobotModel& model, const Vec3& theta_IB, const Vec3& r_IB,
                           const Eigen::Ref<const Eigen::VectorXd>& q, KinematicsData* d) {
  d->q = q;
  d->R_IB = RotationFromEulerZyx(theta_IB);
  d->r_IB = r_IB;
  CalcTreePositions(model.full_tree(), d->q, &d->tree);
}

Eigen::Isometry3d BodyPose(const KinematicsData& d, int body) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = d.R_IB * d.tree.R_BS[body];
  X.translation() = d.r_IB + d.R_IB * d.tree.r_BS[body];
  return X;
}

Vec3 FootPositionInBase(const RobotModel& model, const KinematicsData& d, int foot) {
  const int b = model.foot_body(foot);
  return d.tree.r_BS[b] + d.tree.R_BS[b] * model.foot_in_body(foot);
}

Vec3 FootPosition(const RobotModel& model, const KinematicsData& d, int foot) {
  return d.r_IB + d.R_IB * FootPositionInBase(model, d, foot);
}

void CalcFootJacobian(const RobotModel& model, const KinematicsData& d, int foot,
                      Eigen::Ref<Eigen::MatrixXd> J) {
  const RigidBodyTree& tree = model.full_tree();
  const Vec3 p = FootPositionInBase(model, d, foot);
  const Mat3& R = d.R_IB;
  J.setZero();
  J.block<3, 3>(0, 0) = R;
  J.block<3, 3>(3, 0) = -R * Skew(p);
  J.block<3, 3>(3, 3) = R;
  for (int s = model.foot_body(foot); s > 0; s = tree.body(s).parent) {
    const Vec6& S = d.tree.S[s];
    const int c = 6 + tree.body(s).joint.q_index;
    J.block<3, 1>(0, c) = R * S.head<3>();
    J.block<3, 1>(3, c) = R * (S.tail<3>() + S.head<3>().cross(p));
  }
}

Vec6 CalcFootJacobianDotTimesV(const RobotModel& model, KinematicsData* d, int foot,
                               const Eigen::Ref<const Eigen::VectorXd>& qd) {
  const RigidBodyTree& tree = model.full_tree();
  // Walk the chain from the base: twist V and spatial acceleration bias A
  // (base and joint accelerations zero), in B.
  int chain[64];
  int len = 0;
  for (int s = model.foot_body(foot); s > 0 && len < 64; s = tree.body(s).parent) chain[len++] = s;
  Vec6 V = qd.head<6>();
  Vec6 A = Vec6::Zero();
  for (int k = len - 1; k >= 0; --k) {
    const int s = chain[k];
    const Vec6 Sqd = d->tree.S[s] * qd[6 + tree.body(s).joint.q_index];
    V += Sqd;
    A += CrossMotionTimes(V, Sqd);
  }
  const Vec3 p = FootPositionInBase(model, *d, foot);
  const Vec3 w = V.head<3>();
  const Vec3 v_p = V.tail<3>() + w.cross(p);
  Vec6 out;
  out << d->R_IB * A.head<3>(), d->R_IB * (A.tail<3>() + A.head<3>().cross(p) + w.cross(v_p));
  return out;
}

}  // namespace vertebra
