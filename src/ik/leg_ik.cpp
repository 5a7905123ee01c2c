// Closed-form leg IK derived from the chain geometry (see leg_ik.h).
//
// HAA-HFE-KFE. Let A be the frame after the HAA motion, n the HFE axis in A
// (the KFE axis is +-n), c the HFE origin in A. Rotations about lines parallel
// to n keep the n-component of every point, so the foot satisfies
//     n . r_AF = lateral                     (lateral-offset plane)
// for all HFE/KFE angles. With x the target in the HAA joint frame and
// r_AF = Rot(a0, -q0) x, this is (Rot(a0, q0) n) . x = lateral, i.e.
//     A cos q0 + B sin q0 = C,
//     A = n_perp . x, B = (a0 x n_perp) . x, C = lateral - (n . a0)(a0 . x),
// with n_perp = n - (n . a0) a0, so q0 = atan2(B, A) +- acos(C / hypot(A, B)).
// The projection of r_AF - c on the plane normal to n is then a planar
// two-link problem with thigh u and shank w (their values at q = 0):
//     |y|^2 = l1^2 + l2^2 + 2 l1 l2 cos(beta),  beta = alpha0 + s q_kfe,
// (s = +-1, KFE axis = s n), beta = +-acos(.), and q_hfe rotates
// u + Rot(beta - alpha0) w onto y.
#include "vertebra/ik/leg_ik.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "bounded_refine.h"

namespace vertebra {

namespace {

constexpr double kTwoPi = 2.0 * M_PI;
constexpr double kPi = M_PI;
constexpr double kParallelTol = 1e-9;   // |a x b| for unit axes to count as parallel
constexpr double kMinLength = 1e-6;     // [m] shortest thigh/shank the closed form accepts

double Cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

// Builds the planar problem for a hip joint at X_A_J1 (axis1 in J1) followed
// by a knee at X_J1_J2 (axis2 in J2) and the foot r_foot in the frame after
// the knee. Returns false when the axes are not parallel or a link is too short.
bool BuildPlanar(const Eigen::Isometry3d& X_A_J1, const Vec3& axis1,
                 const Eigen::Isometry3d& X_J1_J2, const Vec3& axis2, const Vec3& r_foot,
                 LegIk::PlanarGeometry* p) {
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

const char* LegIkMethodName(LegIkMethod method) {
  switch (method) {
    case LegIkMethod::kClosedFormHaaHfeKfe: return "closed_form_haa_hfe_kfe";
    case LegIkMethod::kClosedFormPlanar: return "closed_form_planar";
    case LegIkMethod::kNumeric: return "numeric";
  }
  return "unknown";
}

Result<LegIk> LegIk::Create(const LegChain& chain, const Eigen::VectorXd& nominal,
                            const std::vector<JointLimits>& limits, const LegIkOptions& options) {
  Result<LegKinematics> kin = LegKinematics::Create(chain);
  if (!kin.ok()) return kin.status().WithContext("LegIk");
  const int n = kin->num_joints();
  if (nominal.size() != n || static_cast<int>(limits.size()) != n) {
    std::ostringstream m;
    m << "LegIk: nominal has " << nominal.size() << " entries and limits " << limits.size()
      << "; expected one per joint (" << n << ")";
    return InvalidArgument(m.str());
  }
  if (!(options.reach_tolerance > 0.0)) {
    return InvalidArgument("LegIk: options.reach_tolerance must be > 0");
  }
  LegIk ik(std::move(*kin));
  ik.options_ = options;
  ik.nominal_ = nominal;
  ik.lower_.resize(n);
  ik.upper_.resize(n);
  for (int i = 0; i < n; ++i) {
    const JointLimits& l = limits[i];
    if (std::isnan(l.lower) || std::isnan(l.upper) || l.lower > l.upper ||
        !std::isfinite(nominal[i])) {
      std::ostringstream m;
      m << "LegIk: joint " << i << ": limits [" << l.lower << ", " << l.upper
        << "] and nominal " << nominal[i] << " must be finite/ordered (lower <= upper)";
      return InvalidArgument(m.str());
    }
    ik.lower_[i] = l.lower;
    ik.upper_[i] = l.upper;
  }

  const LegChain& c = ik.kin_.chain();
  bool all_revolute = true;
  for (const LegChainJoint& j : c.joints) all_revolute &= j.type == JointType::kRevolute;
  if (!options.force_numeric && all_revolute && n == 3) {
    PlanarGeometry p;
    const Vec3 a0 = c.joints[0].axis;  // normalised by LegKinematics
    if (BuildPlanar(c.joints[1].X_prev_joint, c.joints[1].axis, c.joints[2].X_prev_joint,
                    c.joints[2].axis, c.r_last_foot, &p) &&
        (p.n - p.n.dot(a0) * a0).norm() > 1e-6) {
      ik.method_ = LegIkMethod::kClosedFormHaaHfeKfe;
      ik.planar_ = p;
      ik.haa_.X_S_J0 = c.joints[0].X_prev_joint;
      ik.haa_.axis = a0;
    }
  } else if (!options.force_numeric && all_revolute && n == 2) {
    PlanarGeometry p;
    if (BuildPlanar(c.joints[0].X_prev_joint, c.joints[0].axis, c.joints[1].X_prev_joint,
                    c.joints[1].axis, c.r_last_foot, &p)) {
      ik.method_ = LegIkMethod::kClosedFormPlanar;
      ik.planar_ = p;
    }
  }

  // Branches from the nominal posture.
  if (ik.method_ != LegIkMethod::kNumeric) {
    const Vec3 r_nom = ik.kin_.CalcFootPosition(ik.nominal_);
    const int k = ik.method_ == LegIkMethod::kClosedFormHaaHfeKfe ? 1 : 0;  // HFE index
    const double beta = ik.planar_.alpha0 + ik.planar_.kfe_sign * ik.nominal_[k + 1];
    ik.planar_.branch = std::sin(beta) >= 0.0 ? 1.0 : -1.0;
    if (k == 1) {
      const Vec3 x = ik.haa_.X_S_J0.inverse() * r_nom;
      const Vec3& a0 = ik.haa_.axis;
      const Vec3 n_perp = ik.planar_.n - ik.planar_.n.dot(a0) * a0;
      const double phi = std::atan2(a0.cross(n_perp).dot(x), n_perp.dot(x));
      ik.haa_.branch = std::remainder(ik.nominal_[0] - phi, kTwoPi) >= 0.0 ? 1.0 : -1.0;
    }
  }
  return ik;
}

bool LegIk::SolvePlanar(const Vec3& r_AF_A, double knee_branch, double* q_hfe,
                        double* q_kfe, double* cos_sin) const {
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
      p.thigh + Eigen::Vector2d(ck * p.shank.x() - sk * p.shank.y(),
                                sk * p.shank.x() + ck * p.shank.y());  // foot at q_hfe = 0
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

bool LegIk::SolveHaaHfeKfe(const Vec3& r_SF_S, double haa_branch, double knee_branch,
                           LegVector* q, double* cos_sin) const {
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
  double q0 = nominal_[0];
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
    clamped = std::abs(C) > options_.reach_tolerance;  // target on the HAA axis
    c0 = std::cos(q0);
    s0 = -std::sin(q0);
  }
  (*q)[0] = q0;
  // Rodrigues: rotate x by -q0 about a0.
  const Vec3 r_AF_A = c0 * x + s0 * a0.cross(x) + (1.0 - c0) * a0.dot(x) * a0;
  clamped |= SolvePlanar(r_AF_A, knee_branch, &(*q)[1], &(*q)[2],
                         cos_sin != nullptr ? cos_sin + 2 : nullptr);
  if (cos_sin != nullptr) cos_sin[0] = c0, cos_sin[1] = -s0;
  return clamped;
}

bool LegIk::WrapAndCheckLimits(LegVector* q) const {
  bool outside = false;
  for (int i = 0; i < num_joints(); ++i) {
    double& qi = (*q)[i];
    const double d = qi - nominal_[i];
    if (!(std::abs(d) <= kPi)) qi = nominal_[i] + std::remainder(d, kTwoPi);  // skip when already close
    if (qi < lower_[i] && qi + kTwoPi <= upper_[i]) qi += kTwoPi;
    if (qi > upper_[i] && qi - kTwoPi >= lower_[i]) qi -= kTwoPi;
    const double slack = 1e-12;  // [rad] round-off at a limit is snapped, not flagged
    if (qi < lower_[i] - slack || qi > upper_[i] + slack) {
      outside = true;
    } else {
      qi = std::clamp(qi, lower_[i], upper_[i]);
    }
  }
  return outside;
}

LegIkResult LegIk::Solve(const Vec3& r_SF_S, LegVector* q, const LegVector* seed,
                         LegFrames* frames) const {
  bool frames_done = false;
  const LegIkResult result = SolveImpl(r_SF_S, q, seed, frames, &frames_done);
  if (frames != nullptr && !frames_done) kin_.CalcJointFrames(*q, frames);
  return result;
}

LegIkResult LegIk::SolveImpl(const Vec3& r_SF_S, LegVector* q, const LegVector* seed,
                             LegFrames* frames, bool* frames_done) const {
  const int n = num_joints();
  q->resize(n);
  LegIkResult result;
  if (!r_SF_S.allFinite()) {  // never NaN out: nominal posture, flagged
    *q = nominal_;
    for (int i = 0; i < n; ++i) (*q)[i] = std::clamp((*q)[i], lower_[i], upper_[i]);
    result.unreachable = true;
    result.distance = std::numeric_limits<double>::infinity();
    return result;
  }
  if (method_ == LegIkMethod::kNumeric) return SolveNumeric(r_SF_S, q, seed);

  double cos_sin[2 * kMaxLegJoints];
  const bool geometric_clamp = SolveClosedForm(r_SF_S, haa_.branch, planar_.branch, q, cos_sin);
  const bool outside = WrapAndCheckLimits(q);
  // Wrapping changes angles by multiples of 2 pi only (or snaps round-off at a
  // limit), so the closed form's own cosines and sines give FK(q).
  Vec3 r_q;
  if (geometric_clamp || outside) {
    r_q = kin_.CalcFootPosition(*q);
  } else if (frames != nullptr) {
    kin_.CalcJointFramesFromSinCos(cos_sin, frames);
    r_q = frames->r_SF_S;
  } else {
    r_q = kin_.CalcFootPositionFromSinCos(cos_sin);
  }
  result.distance = (r_q - r_SF_S).norm();
  const double tol = options_.reach_tolerance;
  if (!geometric_clamp && !outside && result.distance <= tol) {
    *frames_done = frames != nullptr;
    return result;
  }

  // Closest reachable answer: bounded refinement from the nominal-branch
  // answer. When that ends against a limit (the limits make the problem
  // multi-modal), it is compared with refinements from the other closed-form
  // branches and from fixed starts (nominal posture, middle and corners of the
  // limit box); the nominal-branch answer is kept unless another is closer by
  // more than the tolerance.
  internal::RefineReport best = internal::RefineBounded(
      kin_, r_SF_S, lower_, upper_, options_.max_refine_iterations, tol, q);
  if (best.distance > tol && best.at_bound && options_.multi_start) {
    LegVector q_try(num_joints());
    const int num_haa = method_ == LegIkMethod::kClosedFormHaaHfeKfe ? 2 : 1;
    const int num_starts = 2 * num_haa + internal::NumRangeStarts(num_joints());
    for (int k = 0; k < num_starts; ++k) {
      if (k < 2 * num_haa) {
        const double hb = (k / 2 == 0) ? haa_.branch : -haa_.branch;
        const double kb = (k % 2 == 0) ? planar_.branch : -planar_.branch;
        if (k == 0) continue;  // the nominal branch, done above
        SolveClosedForm(r_SF_S, hb, kb, &q_try);
        WrapAndCheckLimits(&q_try);
      } else {
        internal::RangeStart(k - 2 * num_haa, nominal_, lower_, upper_, &q_try);
      }
      const internal::RefineReport rep = internal::RefineBounded(
          kin_, r_SF_S, lower_, upper_, options_.max_refine_iterations, tol, &q_try);
      if (rep.distance < best.distance - tol) {
        best = rep;
        *q = q_try;
      }
    }
  }
  result.distance = best.distance;
  if (result.distance > tol) {
    result.limit_clamped = best.at_bound;
    result.unreachable = geometric_clamp || !best.at_bound;
  }
  return result;
}

bool LegIk::SolveClosedForm(const Vec3& r_SF_S, double haa_branch, double knee_branch,
                            LegVector* q, double* cos_sin) const {
  if (method_ == LegIkMethod::kClosedFormHaaHfeKfe) {
    return SolveHaaHfeKfe(r_SF_S, haa_branch, knee_branch, q, cos_sin);
  }
  bool clamped = SolvePlanar(r_SF_S, knee_branch, &(*q)[0], &(*q)[1], cos_sin);
  // A two-joint leg reaches only its plane; the normal offset stays.
  clamped |= std::abs(planar_.n.dot(r_SF_S) - planar_.lateral) > options_.reach_tolerance;
  return clamped;
}

}  // namespace vertebra
