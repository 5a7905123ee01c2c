#include "vertebra/model/leg_chain.h"

#include <cassert>
#include <algorithm>
#include <cmath>
#include <sstream>

namespace vertebra {

namespace {

bool IsFinite(const Eigen::Isometry3d& X) { return X.matrix().allFinite(); }

// R * Rot(a, q) for a unit axis a (Rodrigues: Rot = c 1 + s [a]x + (1 - c) a a^T).
// For a = sign * e_k only the two other columns of R change.
inline void TimesRotation(Mat3* R, const Vec3& a, int axis_index, double axis_sign, double c,
                          double s) {
  if (axis_index >= 0) {
    const int i1 = (axis_index + 1) % 3, i2 = (axis_index + 2) % 3;
    const double ss = axis_sign * s;
    const Vec3 c1 = R->col(i1), c2 = R->col(i2);
    R->col(i1) = c * c1 + ss * c2;
    R->col(i2) = c * c2 - ss * c1;
    return;
  }
  const double t = 1.0 - c;
  Mat3 rot;
  rot << c + t * a.x() * a.x(), t * a.x() * a.y() - s * a.z(), t * a.x() * a.z() + s * a.y(),
      t * a.x() * a.y() + s * a.z(), c + t * a.y() * a.y(), t * a.y() * a.z() - s * a.x(),
      t * a.x() * a.z() - s * a.y(), t * a.y() * a.z() + s * a.x(), c + t * a.z() * a.z();
  *R = *R * rot;
}

}  // namespace

// Frame after joint i, as (R, p) in S; advances through joint i's fixed
// transform and then its motion. Origin and axis of joint i (before its
// motion) are written when the pointers are not null.
struct LegKinematicsAccess {
  // cos_q, sin_q: cos and sin of q for a revolute joint (unused for prismatic).
  [[gnu::always_inline]] static inline void Advance(const LegKinematics& k, int i, double q,
                                                    double cos_q, double sin_q, Mat3* R, Vec3* p,
                                                    Vec3* origin, Vec3* axis) {
    const LegChainJoint& j = k.chain_.joints[i];
    *p += *R * j.X_prev_joint.translation();
    if (!k.prev_no_rotation_[i]) *R = *R * j.X_prev_joint.linear();
    const int ai = k.axis_index_[i];
    const Vec3 a = ai >= 0 ? Vec3(k.axis_sign_[i] * R->col(ai)) : Vec3(*R * j.axis);
    if (origin) *origin = *p;
    if (axis) *axis = a;
    if (j.type == JointType::kRevolute) {
      TimesRotation(R, j.axis, ai, k.axis_sign_[i], cos_q, sin_q);
    } else {
      *p += q * a;
    }
  }
};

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
  for (int i = 0; i < k.n_; ++i) {
    const LegChainJoint& j = k.chain_.joints[i];
    k.axis_index_[i] = -1;
    k.axis_sign_[i] = 1.0;
    for (int e = 0; e < 3; ++e) {
      if (std::abs(j.axis[e]) == 1.0 &&
          j.axis[(e + 1) % 3] == 0.0 && j.axis[(e + 2) % 3] == 0.0) {
        k.axis_index_[i] = e;
        k.axis_sign_[i] = j.axis[e] > 0 ? 1.0 : -1.0;
      }
    }
    k.prev_no_rotation_[i] = j.X_prev_joint.linear() == Mat3::Identity();
  }
  return k;
}

void LegKinematics::CalcJointAxes(const Eigen::Ref<const Eigen::VectorXd>& q,
                                  std::array<Vec3, kMaxLegJoints>* origin_S,
                                  std::array<Vec3, kMaxLegJoints>* axis_S,
                                  Vec3* r_SF_S) const {
  assert(q.size() == n_ && "LegKinematics: q must have num_joints() entries");
  Mat3 R = Mat3::Identity();  // frame after joint i-1, in S
  Vec3 p = Vec3::Zero();
  for (int i = 0; i < n_; ++i) LegKinematicsAccess::Advance(*this, i, q[i], std::cos(q[i]), std::sin(q[i]), &R, &p,
                                                  &(*origin_S)[i], &(*axis_S)[i]);
  *r_SF_S = p + R * chain_.r_last_foot;
}

Vec3 LegKinematics::CalcFootPosition(const Eigen::Ref<const Eigen::VectorXd>& q) const {
  assert(q.size() == n_ && "LegKinematics: q must have num_joints() entries");
  Mat3 R = Mat3::Identity();
  Vec3 p = Vec3::Zero();
  for (int i = 0; i < n_; ++i)
    LegKinematicsAccess::Advance(*this, i, q[i], std::cos(q[i]), std::sin(q[i]), &R, &p, nullptr,
                                 nullptr);
  return p + R * chain_.r_last_foot;
}

Vec3 LegKinematics::CalcFootPositionFromSinCos(const double* cos_sin) const {
  Mat3 R = Mat3::Identity();
  Vec3 p = Vec3::Zero();
  for (int i = 0; i < n_; ++i)
    LegKinematicsAccess::Advance(*this, i, 0.0, cos_sin[2 * i], cos_sin[2 * i + 1], &R, &p,
                                 nullptr, nullptr);
  return p + R * chain_.r_last_foot;
}

void LegKinematics::CalcJointFramesFromSinCos(const double* cos_sin, LegFrames* frames) const {
  Mat3 R = Mat3::Identity();
  Vec3 p = Vec3::Zero();
  for (int i = 0; i < n_; ++i)
    LegKinematicsAccess::Advance(*this, i, 0.0, cos_sin[2 * i], cos_sin[2 * i + 1], &R, &p,
                                 &frames->origin_S[i], &frames->axis_S[i]);
  frames->r_SF_S = p + R * chain_.r_last_foot;
}

void LegKinematics::CalcFootJacobianFromAxes(const std::array<Vec3, kMaxLegJoints>& p,
                                             const std::array<Vec3, kMaxLegJoints>& a,
                                             const Vec3& r, LegJacobian* J) const {
  J->resize(3, n_);
  for (int i = 0; i < n_; ++i) {
    // Revolute: a_i x (r_F - p_i) [m/rad]; prismatic: a_i [m/m].
    J->col(i) = chain_.joints[i].type == JointType::kRevolute ? Vec3(a[i].cross(r - p[i]))
                                                               : a[i];
  }
}

void LegKinematics::CalcFootJacobian(const Eigen::Ref<const Eigen::VectorXd>& q, Vec3* r_SF_S,
                                     LegJacobian* J) const {
  std::array<Vec3, kMaxLegJoints> p, a;
  Vec3 r;
  CalcJointAxes(q, &p, &a, &r);
  if (r_SF_S != nullptr) *r_SF_S = r;
  if (J == nullptr) return;
  CalcFootJacobianFromAxes(p, a, r, J);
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
  std::array<Vec3, kMaxLegJoints> p, a;
  Vec3 r;
  CalcJointAxes(q, &p, &a, &r);
  if (r_SF_S != nullptr) *r_SF_S = r;
  if (J_out != nullptr) CalcFootJacobianFromAxes(p, a, r, J_out);
  return CalcFootBiasFromAxes(p, a, r, qd);
}

Vec3 LegKinematics::CalcFootBiasFromAxes(const std::array<Vec3, kMaxLegJoints>& p,
                                         const std::array<Vec3, kMaxLegJoints>& a, const Vec3& r,
                                         const Eigen::Ref<const Eigen::VectorXd>& qd) const {
  assert(qd.size() == n_ && "LegKinematics: qd must have num_joints() entries");
  std::array<Vec3, kMaxLegJoints> col;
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
  return bias;
}

void CalcJacobianRateMatrix(const LegFrames& frames, const LegJacobian& J,
                            const Eigen::Ref<const Eigen::VectorXd>& v, LegJacobian* M) {
  const int n = static_cast<int>(J.cols());
  M->setZero(3, n);
  for (int k = 0; k < n; ++k)
    for (int i = 0; i < n; ++i) {
      const int lo = std::min(i, k), hi = std::max(i, k);
      M->col(k) += v[i] * frames.axis_S[lo].cross(J.col(hi));
    }
}

void CalcJacobianForceMatrix(const LegFrames& frames, const LegJacobian& J, const Vec3& f,
                             Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor,
                                           kMaxLegJoints, kMaxLegJoints>* N) {
  const int n = static_cast<int>(J.cols());
  N->resize(n, n);
  for (int k = 0; k < n; ++k)
    for (int i = k; i < n; ++i) {
      // d col_i / d q_k = a_k x col_i for k <= i; f . (a x b) = a . (b x f).
      const double v = frames.axis_S[k].dot(J.col(i).cross(f));
      (*N)(i, k) = v;
      (*N)(k, i) = v;
    }
}

}  // namespace vertebra
