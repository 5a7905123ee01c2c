#include "vertebra/model/leg_chain.h"

#include <cassert>
#include <cmath>
#include <sstream>

namespace vertebra {

namespace {

bool IsFinite(const Eigen::Isometry3d& X) { return X.matrix().allFinite(); }

// Motion of a joint about/along `axis` (unit, in the joint frame).
Eigen::Isometry3d JointMotion(const LegChainJoint& joint, double q) {
  Eigen::Isometry3d M = Eigen::Isometry3d::Identity();
  if (joint.type == JointType::kRevolute) {
    M.linear() = Eigen::AngleAxisd(q, joint.axis).toRotationMatrix();
  } else {
    M.translation() = q * joint.axis;
  }
  return M;
}

}  // namespace

Status ValidateLegChain(const LegChain& chain) {
  const int n = static_cast<int>(chain.joints.size());
  if (n < 1 || n > kMaxLegJoints) {
    std::ostringstream m;
    m << "leg chain has " << n << " joints; expected 1.." << kMaxLegJoints;
    return InvalidArgument(m.str());
  }
  for (int i = 0; i < n; ++i) {
    const LegChainJoint& j = chain.joints[i];
    const double norm = j.axis.norm();
    if (!std::isfinite(norm) || norm < 1e-9) {
      std::ostringstream m;
      m << "leg chain joint " << i << ": axis (" << j.axis.transpose()
        << ") must be finite and nonzero";
      return InvalidArgument(m.str());
    }
    if (!IsFinite(j.X_prev_joint)) {
      std::ostringstream m;
      m << "leg chain joint " << i << ": X_prev_joint has non-finite entries";
      return InvalidArgument(m.str());
    }
  }
  if (!chain.r_last_foot.allFinite()) {
    return InvalidArgument("leg chain: r_last_foot has non-finite entries");
  }
  return Status::Ok();
}

Result<LegKinematics> LegKinematics::Create(const LegChain& chain) {
  VERTEBRA_RETURN_IF_ERROR(ValidateLegChain(chain));
  LegKinematics k;
  k.chain_ = chain;
  for (LegChainJoint& j : k.chain_.joints) j.axis.normalize();
  k.n_ = static_cast<int>(chain.joints.size());
  return k;
}

void LegKinematics::CalcJointAxes(const Eigen::Ref<const Eigen::VectorXd>& q,
                                  std::array<Vec3, kMaxLegJoints>* origin_S,
                                  std::array<Vec3, kMaxLegJoints>* axis_S,
                                  Vec3* r_SF_S) const {
  assert(q.size() == n_ && "LegKinematics: q must have num_joints() entries");
  Eigen::Isometry3d X_S = Eigen::Isometry3d::Identity();  // frame after joint i-1, in S
  for (int i = 0; i < n_; ++i) {
    const LegChainJoint& j = chain_.joints[i];
    X_S = X_S * j.X_prev_joint;  // joint frame i before its motion
    (*origin_S)[i] = X_S.translation();
    (*axis_S)[i] = X_S.linear() * j.axis;
    X_S = X_S * JointMotion(j, q[i]);
  }
  *r_SF_S = X_S * chain_.r_last_foot;
}

Vec3 LegKinematics::CalcFootPosition(const Eigen::Ref<const Eigen::VectorXd>& q) const {
  assert(q.size() == n_ && "LegKinematics: q must have num_joints() entries");
  Eigen::Isometry3d X_S = Eigen::Isometry3d::Identity();
  for (int i = 0; i < n_; ++i) {
    X_S = X_S * chain_.joints[i].X_prev_joint * JointMotion(chain_.joints[i], q[i]);
  }
  return X_S * chain_.r_last_foot;
}

void LegKinematics::CalcFootJacobian(const Eigen::Ref<const Eigen::VectorXd>& q, Vec3* r_SF_S,
                                     LegJacobian* J) const {
  std::array<Vec3, kMaxLegJoints> p, a;
  Vec3 r;
  CalcJointAxes(q, &p, &a, &r);
  if (r_SF_S != nullptr) *r_SF_S = r;
  if (J == nullptr) return;
  J->resize(3, n_);
  for (int i = 0; i < n_; ++i) {
    // Revolute: a_i x (r_F - p_i) [m/rad]; prismatic: a_i [m/m].
    J->col(i) = chain_.joints[i].type == JointType::kRevolute ? Vec3(a[i].cross(r - p[i]))
                                                               : a[i];
  }
}

// Jd qd = sum_i qd_i d/dt(col_i). With omega_<i = sum_{k<i, revolute} a_k qd_k
// (angular velocity of the frame carrying joint i, relative to S):
//   d a_i / dt               = omega_<i x a_i
//   d (r_F - p_i) / dt       = omega_<i x (r_F - p_i) + sum_{k>=i} col_k qd_k
// so revolute columns change by (omega_<i x a_i) x (r_F - p_i) + a_i x d(r_F - p_i)/dt
// and prismatic ones by omega_<i x a_i.
Vec3 LegKinematics::CalcFootBias(const Eigen::Ref<const Eigen::VectorXd>& q,
                                 const Eigen::Ref<const Eigen::VectorXd>& qd, Vec3* r_SF_S,
                                 LegJacobian* J_out) const {
  assert(qd.size() == n_ && "LegKinematics: qd must have num_joints() entries");
  std::array<Vec3, kMaxLegJoints> p, a, col;
  Vec3 r;
  CalcJointAxes(q, &p, &a, &r);
  for (int i = 0; i < n_; ++i) {
    col[i] = chain_.joints[i].type == JointType::kRevolute ? Vec3(a[i].cross(r - p[i])) : a[i];
  }
  // tail_v[i] = sum_{k>=i} col_k qd_k, accumulated from the foot up.
  std::array<Vec3, kMaxLegJoints + 1> tail_v;
  tail_v[n_] = Vec3::Zero();
  for (int i = n_ - 1; i >= 0; --i) tail_v[i] = tail_v[i + 1] + col[i] * qd[i];

  Vec3 bias = Vec3::Zero();
  Vec3 omega = Vec3::Zero();  // omega_<i [rad/s], in S
  for (int i = 0; i < n_; ++i) {
    const Vec3 a_dot = omega.cross(a[i]);
    if (chain_.joints[i].type == JointType::kRevolute) {
      const Vec3 d = r - p[i];
      const Vec3 d_dot = omega.cross(d) + tail_v[i];
      bias += qd[i] * (a_dot.cross(d) + a[i].cross(d_dot));
      omega += a[i] * qd[i];
    } else {
      bias += qd[i] * a_dot;
    }
  }
  if (r_SF_S != nullptr) *r_SF_S = r;
  if (J_out != nullptr) {
    J_out->resize(3, n_);
    for (int i = 0; i < n_; ++i) J_out->col(i) = col[i];
  }
  return bias;
}

}  // namespace vertebra
