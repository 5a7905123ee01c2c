// Closed-form leg IK derived from the chain geometry (see leg_ik.h).
//
// The closed forms themselves live in model/leg_ik_closed_form.{h,cpp} (shared
// with the joint-space constraint families); this file adds limits, wrapping
// near nominal and the refinement of unreachable targets.
#include "vertebra/ik/leg_ik.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "bounded_refine.h"

namespace vertebra {

namespace {

constexpr double kTwoPi = 2.0 * M_PI;
constexpr double kPi = M_PI;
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

  ik.closed_ = options.force_numeric ? LegClosedFormIk()
                                     : LegClosedFormIk::Create(ik.kin_, nominal, options.reach_tolerance);
  switch (ik.closed_.kind()) {
    case LegClosedFormKind::kHaaHfeKfe: ik.method_ = LegIkMethod::kClosedFormHaaHfeKfe; break;
    case LegClosedFormKind::kPlanar: ik.method_ = LegIkMethod::kClosedFormPlanar; break;
    case LegClosedFormKind::kNone: ik.method_ = LegIkMethod::kNumeric; break;
  }
  return ik;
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
  const bool geometric_clamp = SolveClosedForm(r_SF_S, haa_geometry().branch, planar_geometry().branch, q, cos_sin);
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
        const double hb = (k / 2 == 0) ? haa_geometry().branch : -haa_geometry().branch;
        const double kb = (k % 2 == 0) ? planar_geometry().branch : -planar_geometry().branch;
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

}  // namespace vertebra
