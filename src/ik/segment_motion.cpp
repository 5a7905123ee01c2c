#include "vertebra/ik/segment_motion.h"

#include <cmath>

#include "vertebra/common/euler.h"
#include "vertebra/model/tree_kinematics.h"

namespace vertebra {

void CalcBaseTwistAndAcceleration(const BaseState& b, Mat3* R_IB, Vec6* V, Vec6* A) {
  // R = Rz(yaw) Ry(pitch) Rx(roll); omega_IB_B = E(theta) thetad with
  // E = [1 0 -sp; 0 cr sr cp; 0 -sr cr cp] (the forms of euler.h, with one
  // sin/cos per angle).
  const double cr = std::cos(b.theta.x()), sr = std::sin(b.theta.x());
  const double cp = std::cos(b.theta.y()), sp = std::sin(b.theta.y());
  const double cy = std::cos(b.theta.z()), sy = std::sin(b.theta.z());
  Mat3 R, E, Edot;
  R << cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,
       sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,
       -sp, cp * sr, cp * cr;
  E << 1.0, 0.0, -sp,
       0.0, cr, sr * cp,
       0.0, -sr, cr * cp;
  const double rd = b.theta_d.x(), pd = b.theta_d.y();
  Edot << 0.0, 0.0, -cp * pd,
          0.0, -sr * rd, cr * cp * rd - sr * sp * pd,
          0.0, -cr * rd, -sr * cp * rd - cr * sp * pd;
  const Vec3 w = E * b.theta_d;
  const Vec3 wd = E * b.theta_dd + Edot * b.theta_d;
  const Vec3 v = R.transpose() * b.r_d;
  const Vec3 vd = R.transpose() * b.r_dd - w.cross(v);
  if (R_IB) *R_IB = R;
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
