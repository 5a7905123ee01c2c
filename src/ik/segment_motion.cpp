#include "vertebra/ik/segment_motion.h"

#include <cmath>

#include "vertebra/common/euler.h"
#include "vertebra/model/tree_kinematics.h"

namespace vertebra {

void CalcBaseTwistAndAcceleration(const BaseState& b, Mat3* R_IB, Vec6* V, Vec6* A) {
  const EulerZyxTerms et(b.theta, /*with_rotation_derivatives=*/false);
  // d/dt E_B = dE_B/droll rolld + dE_B/dpitch pitchd (E_B does not depend on yaw).
  const Mat3 Edot = et.dE[0] * b.theta_d.x() + et.dE[1] * b.theta_d.y();
  const Vec3 w = et.E * b.theta_d;
  const Vec3 wd = et.E * b.theta_dd + Edot * b.theta_d;
  const Vec3 v = et.R.transpose() * b.r_d;
  const Vec3 vd = et.R.transpose() * b.r_dd - w.cross(v);
  if (R_IB) *R_IB = et.R;
  if (V) *V << w, v;
  if (A) *A << wd, vd;
}

SegmentMotionCalculator::SegmentMotionCalculator(const RigidBodyTree& tree)
    : tree_(&tree),
      data_(tree),
      V_(tree.num_bodies(), Vec6::Zero()),
      A_(tree.num_bodies(), Vec6::Zero()),
      segments_(tree.num_bodies()),
      X_BS_(tree.num_bodies(), Eigen::Isometry3d::Identity()) {}

Status SegmentMotionCalculator::Calc(const BaseState& base,
                                     const Eigen::Ref<const Eigen::VectorXd>& q,
                                     const Eigen::Ref<const Eigen::VectorXd>& qd,
                                     const Eigen::Ref<const Eigen::VectorXd>& qdd) {
  const int nj = tree_->num_joints();
  if (q.size() != nj || qd.size() != nj || qdd.size() != nj) {
    return InvalidArgument("SegmentMotionCalculator::Calc: q, qd and qdd must have " +
                           std::to_string(nj) + " entries (the tree's joints)");
  }
  if (!q.allFinite() || !qd.allFinite() || !qdd.allFinite() || !base.r.allFinite() ||
      !base.r_d.allFinite() || !base.r_dd.allFinite() || !base.theta.allFinite() ||
      !base.theta_d.allFinite() || !base.theta_dd.allFinite()) {
    return InvalidArgument("SegmentMotionCalculator::Calc: non-finite input");
  }
  // Poses and joint axes only (CalcTreePositions would also form inertias).
  const int nb = tree_->num_bodies();
  data_.R_BS[0].setIdentity();
  data_.r_BS[0].setZero();
  data_.S[0].setZero();
  for (int s = 1; s < nb; ++s) {
    const TreeJoint& jt = tree_->body(s).joint;
    Mat3 R_BJ;
    Vec3 r_BJ;
    CalcJointFrame(*tree_, data_, s, q[jt.q_index], &R_BJ, &r_BJ);
    const Vec3 a_B = R_BJ * (jt.sign * jt.axis);
    if (jt.type == JointType::kRevolute) {
      data_.S[s] << a_B, r_BJ.cross(a_B);
    } else {
      data_.S[s] << Vec3::Zero(), a_B;
    }
    data_.R_BS[s] = R_BJ * jt.X_post_child.linear();
    data_.r_BS[s] = r_BJ + R_BJ * jt.X_post_child.translation();
  }
  Mat3 R_IB;
  CalcBaseTwistAndAcceleration(base, &R_IB, &V_[0], &A_[0]);
  const int n = tree_->num_bodies();
  for (int s = 1; s < n; ++s) {
    const TreeBody& b = tree_->body(s);
    const int j = b.joint.q_index;
    const Vec6 Sqd = data_.S[s] * qd[j];
    V_[s] = V_[b.parent] + Sqd;
    A_[s] = A_[b.parent] + data_.S[s] * qdd[j] + CrossMotionTimes(V_[s], Sqd);
  }
  for (int s = 0; s < n; ++s) {
    const Mat3& R_BS = data_.R_BS[s];
    const Vec3& r_BS = data_.r_BS[s];
    X_BS_[s].linear() = R_BS;
    X_BS_[s].translation() = r_BS;
    SegmentMotion& m = segments_[s];
    m.X_IS.linear() = R_IB * R_BS;
    m.X_IS.translation() = base.r + R_IB * r_BS;
    // Motion vector from B (at B's origin) to S: same omega, velocity of the
    // point at S's origin, then rotate into S.
    const Vec3 w = V_[s].head<3>(), wd = A_[s].head<3>();
    m.V_IS_S.head<3>() = R_BS.transpose() * w;
    m.V_IS_S.tail<3>() = R_BS.transpose() * (V_[s].tail<3>() + w.cross(r_BS));
    m.A_IS_S.head<3>() = R_BS.transpose() * wd;
    m.A_IS_S.tail<3>() = R_BS.transpose() * (A_[s].tail<3>() + wd.cross(r_BS));
  }
  return Status::Ok();
}

}  // namespace vertebra
