// Closed-form leg IK from the chain geometry (derivation in leg_ik_closed_form.h).
#include "vertebra/model/leg_ik_closed_form.h"

#include <algorithm>
#include <cmath>

namespace vertebra {

namespace {

constexpr double kTwoPi = 2.0 * M_PI;
constexpr double kParallelTol = 1e-9;  // |a x b| for unit axes to count as parallel
constexpr double kMinLength = 1e-6;    // [m] shortest thigh/shank the closed form accepts

double Cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

// Builds the planar problem for a hip joint at X_A_J1 (axis1 in J1) followed
// by a knee at X_J1_J2 (axis2 in J2) and the foot r_foot in the frame after
// the knee. Returns false when the axes are not parallel or a link is too short.
bool BuildPlanar(const Eigen::Isometry3d& X_A_J1, const Vec3& axis1, const Eigen::Isometry3d& X_J1_J2,
                 const Vec3& axis2, const Vec3& r_foot, LegClosedFormIk::PlanarGeometry* p) {
  const Vec3 a1 = axis1.normalized();
  const Vec3 a2_J1 = X_J1_J2.linear() * axis2.normalized();
  if (a1.cross(a2_J1).norm() > kParallelTol) return false;
  p->kfe_sign = a1.dot(a2_J1) > 0.0 ? 1.0 : -1.0;
  p->c = X_A_J1.translation();
  p->n = X_A_J1.linear() * a1;
  const Vec3 k0 = X_A_J1 * X_J1_J2.translation();  // knee origin in A at q = 0
  const Vec3 f0 = X_A_J1 * (X_J1_J2 * r_foot);     // foot in A at q = 0
  p->lateral = p->n.dot(f0);
  Vec3 e1 = f0 - p->c;
  e1 -= p->n.dot(e1) * p->n;
  if (e1.norm() < kMinLength) e1 = p->n.unitOrthogonal();
  p->e1 = e1.normalized();
  p->e2 = p->n.cross(p->e1);
  const Vec3 u = k0 - p->c, w = f0 - k0;
  p->thigh = Eigen::Vector2d(p->e1.dot(u), p->e2.dot(u));
  p->shank = Eigen::Vector2d(p->e1.dot(w), p->e2.dot(w));
  p->l1 = p->thigh.norm();
  p->l2 = p->shank.norm();
  if (p->l1 < kMinLength || p->l2 < kMinLength) return false;
  p->alpha0 = std::atan2(Cross2(p->thigh, p->shank), p->thigh.dot(p->shank));
  p->cos_alpha0 = std::cos(p->alpha0);
  p->sin_alpha0 = std::sin(p->alpha0);
  return true;
}

}  // namespace

LegClosedFormIk LegClosedFormIk::Create(const LegKinematics& kin, const Eigen::VectorXd& nominal, double tolerance) {
  LegClosedFormIk ik;
  ik.tolerance_ = tolerance;
  ik.n_ = kin.num_joints();
  const LegChain& c = kin.chain();
  bool all_revolute = true;
  for (const LegChainJoint& j : c.joints) all_revolute &= j.type == JointType::kRevolute;
  if (!all_revolute || nominal.size() != ik.n_) return ik;
  if (ik.n_ == 3) {
    PlanarGeometry p;
    const Vec3 a0 = c.joints[0].axis;
    if (BuildPlanar(c.joints[1].X_prev_joint, c.joints[1].axis, c.joints[2].X_prev_joint, c.joints[2].axis,
                    c.r_last_foot, &p) &&
        (p.n - p.n.dot(a0) * a0).norm() > 1e-6) {
      ik.kind_ = LegClosedFormKind::kHaaHfeKfe;
      ik.planar_ = p;
      ik.haa_.X_S_J0 = c.joints[0].X_prev_joint;
      ik.haa_.axis = a0;
    }
  } else if (ik.n_ == 2) {
    PlanarGeometry p;
    if (BuildPlanar(c.joints[0].X_prev_joint, c.joints[0].axis, c.joints[1].X_prev_joint, c.joints[1].axis,
                    c.r_last_foot, &p)) {
      ik.kind_ = LegClosedFormKind::kPlanar;
      ik.planar_ = p;
    }
  }
  if (ik.kind_ == LegClosedFormKind::kNone) return ik;
  // Branches from the nominal posture.
  const Vec3 r_nom = kin.CalcFootPosition(nominal);
  const int k = ik.kind_ == LegClosedFormKind::kHaaHfeKfe ? 1 : 0;  // HFE index
  const double beta = ik.planar_.alpha0 + ik.planar_.kfe_sign * nominal[k + 1];
  ik.planar_.branch = std::sin(beta) >= 0.0 ? 1.0 : -1.0;
  ik.nominal0_ = nominal[0];
  if (k == 1) {
    const Vec3 x = ik.haa_.X_S_J0.inverse() * r_nom;
    const Vec3& a0 = ik.haa_.axis;
    const Vec3 n_perp = ik.planar_.n - ik.planar_.n.dot(a0) * a0;
    const double phi = std::atan2(a0.cross(n_perp).dot(x), n_perp.dot(x));
    ik.haa_.branch = std::remainder(nominal[0] - phi, kTwoPi) >= 0.0 ? 1.0 : -1.0;
  }
  return ik;
}

bool LegClosedFormIk::SolvePlanar(const Vec3& r_AF_A, double knee_branch, double* q_hfe, double* q_kfe,
                                  double* cos_sin) const {
  const PlanarGeometry& p = planar_;
  const Vec3 d = r_AF_A - p.c;
  const Eigen::Vector2d y(p.e1.dot(d), p.e2.dot(d));
  const double cos_beta = (y.squaredNorm() - p.l1 * p.l1 - p.l2 * p.l2) / (2.0 * p.l1 * p.l2);
  const bool clamped = !(std::abs(cos_beta) <= 1.0);
  const double cb = std::clamp(cos_beta, -1.0, 1.0);
  const double beta = knee_branch * std::acos(cb);
  *q_kfe = p.kfe_sign * (beta - p.alpha0);
  // cos and sin of beta - alpha0 without trigonometric calls.
  const double sb = knee_branch * std::sqrt(std::max(0.0, 1.0 - cb * cb));
  const double ca = p.cos_alpha0, sa = p.sin_alpha0;
  const double ck = cb * ca + sb * sa, sk = sb * ca - cb * sa;
  const Eigen::Vector2d v =
      p.thigh + Eigen::Vector2d(ck * p.shank.x() - sk * p.shank.y(), sk * p.shank.x() + ck * p.shank.y());
  const double sy = Cross2(v, y), cy = v.dot(y);
  *q_hfe = std::atan2(sy, cy);
  if (cos_sin != nullptr) {
    const double h = std::sqrt(sy * sy + cy * cy);
    cos_sin[0] = h > 0.0 ? cy / h : 1.0;
    cos_sin[1] = h > 0.0 ? sy / h : 0.0;
    cos_sin[2] = ck;
    cos_sin[3] = p.kfe_sign * sk;
  }
  return clamped;
}

bool LegClosedFormIk::SolveHaaHfeKfe(const Vec3& r_SF_S, double haa_branch, double knee_branch, LegVector* q,
                                     double* cos_sin) const {
  // Target in the HAA joint frame (X_S_J0 is rigid: inverse = transpose).
  const Vec3 x = haa_.X_S_J0.linear().transpose() * (r_SF_S - haa_.X_S_J0.translation());
  const Vec3& a0 = haa_.axis;
  const Vec3& n = planar_.n;
  const double n_a0 = n.dot(a0);
  const Vec3 n_perp = n - n_a0 * a0;
  const double A = n_perp.dot(x), B = a0.cross(n_perp).dot(x);
  const double C = planar_.lateral - n_a0 * a0.dot(x);
  const double rho = std::sqrt(A * A + B * B);
  bool clamped = false;
  double q0 = nominal0_;
  double c0, s0;  // cos(q0), -sin(q0)
  if (rho > 1e-12) {
    const double ratio = C / rho;
    clamped = !(std::abs(ratio) <= 1.0);
    const double r = std::clamp(ratio, -1.0, 1.0);
    q0 = std::atan2(B, A) + haa_branch * std::acos(r);
    // q0 = phi + branch acos(r), cos(phi) = A / rho, sin(phi) = B / rho.
    const double cp = A / rho, sp = B / rho, sr = haa_branch * std::sqrt(std::max(0.0, 1.0 - r * r));
    c0 = cp * r - sp * sr;
    s0 = -(sp * r + cp * sr);
  } else {
    clamped = std::abs(C) > tolerance_;  // target on the HAA axis
    c0 = std::cos(q0);
    s0 = -std::sin(q0);
  }
  (*q)[0] = q0;
  // Rodrigues: rotate x by -q0 about a0.
  const Vec3 r_AF_A = c0 * x + s0 * a0.cross(x) + (1.0 - c0) * a0.dot(x) * a0;
  clamped |= SolvePlanar(r_AF_A, knee_branch, &(*q)[1], &(*q)[2], cos_sin != nullptr ? cos_sin + 2 : nullptr);
  if (cos_sin != nullptr) cos_sin[0] = c0, cos_sin[1] = -s0;
  return clamped;
}

bool LegClosedFormIk::Solve(const Vec3& r_SF_S, double haa_branch, double knee_branch, LegVector* q,
                            double* cos_sin) const {
  q->resize(n_);
  if (kind_ == LegClosedFormKind::kHaaHfeKfe) return SolveHaaHfeKfe(r_SF_S, haa_branch, knee_branch, q, cos_sin);
  bool clamped = SolvePlanar(r_SF_S, knee_branch, &(*q)[0], &(*q)[1], cos_sin);
  // A two-joint leg reaches only its plane; the normal offset stays.
  clamped |= std::abs(planar_.n.dot(r_SF_S) - planar_.lateral) > tolerance_;
  return clamped;
}

LegClosedFormIk::Reach LegClosedFormIk::CalcReach(const Vec3& r_SF_S) const {
  Reach out;
  const PlanarGeometry& p = planar_;
  Eigen::Matrix<double, 2, 3> E;
  E.row(0) = p.e1.transpose();
  E.row(1) = p.e2.transpose();
  Vec3 r_AF = r_SF_S;
  Mat3 d_rAF = Mat3::Identity();
  Mat3 M = Mat3::Identity();  // r_AF = M (r_SF_S - origin), a rotation
  if (kind_ == LegClosedFormKind::kHaaHfeKfe) {
    LegVector q(3);
    double cs[6];
    SolveHaaHfeKfe(r_SF_S, haa_.branch, p.branch, &q, cs);
    const double c0 = cs[0], s0 = -cs[1];  // cos(q0), -sin(q0)
    const Vec3& a0 = haa_.axis;
    const Mat3 Rm = c0 * Mat3::Identity() + s0 * Skew(a0) + (1.0 - c0) * a0 * a0.transpose();  // Rot(a0, -q0)
    M = Rm * haa_.X_S_J0.linear().transpose();
    r_AF = M * (r_SF_S - haa_.X_S_J0.translation());
    const Vec3 a_x_r = a0.cross(r_AF);
    const double den = p.n.dot(a_x_r);
    d_rAF = M;
    if (std::abs(den) > 1e-9) d_rAF -= a_x_r * (p.n.transpose() * M) / den;
  }
  const Eigen::Vector2d y = E * (r_AF - p.c);
  out.value = y.norm();
  if (out.value > 1e-12) {
    out.d_r = (y.transpose() / out.value) * E * d_rAF;
    if (!out.d_r.isZero()) out.radial = M.transpose() * (E.transpose() * (y / out.value));
  }
  return out;
}

}  // namespace vertebra
