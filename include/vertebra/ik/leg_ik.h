// Position inverse kinematics of one leg (Eq. 3-7 with the torso joints
// given): joint positions q [rad] that put the foot point at r_SF_S [m], the
// foot position in the frame of the torso segment S carrying the leg.
//
// The solver inspects the LegChain once, at construction:
//  - three revolute joints whose 2nd and 3rd axes are parallel and whose 2nd
//    axis is not parallel to the 1st (HAA-HFE-KFE, any frame rotations, axis
//    signs, offsets, knee direction): closed form (kClosedFormHaaHfeKfe);
//  - two revolute joints with parallel axes: planar closed form (kClosedFormPlanar);
//  - anything else: numeric solve with Ceres, joint limits as bounds (kNumeric).
// Branch rule (closed forms): the answer lies on the branch that contains the
// nominal posture. Of the two HAA roots q0 = phi +- acos(C / rho) of the
// lateral-offset circle, HAA takes the sign the nominal posture has (the side
// of the HAA plane the foot is on), and the knee bends to the side it bends at
// nominal (sign of sin(beta), beta the thigh-to-shank angle). Every angle is
// then taken modulo 2 pi closest to its nominal value (or inside the limits).
// Near nominal this is the branch closest to nominal; unlike a per-target
// "closest" test it never switches branch along a trajectory that stays inside
// the workspace.
//
// An unreachable or limit-violating target gives the closest reachable answer
// (a local minimiser of |FK(q) - r_SF_S| with q inside the limits, by bounded
// Levenberg-Marquardt from the clamped closed-form answer), flags and the
// remaining distance. The output is always finite.
//
// Cost and memory: the closed-form paths take about 1-3 us and never allocate,
// also when a target is flagged (then 20 us to 1 ms for the refinement). The
// numeric path allocates inside Ceres (about 40 us per reachable target).
#pragma once

#include <vector>

#include <Eigen/Core>

#include "vertebra/common/spatial.h"
#include "vertebra/common/status.h"
#include "vertebra/model/leg_chain.h"
#include "vertebra/model/leg_ik_closed_form.h"
#include "vertebra/model/robot_model.h"

namespace vertebra {

enum class LegIkMethod { kClosedFormHaaHfeKfe, kClosedFormPlanar, kNumeric };
const char* LegIkMethodName(LegIkMethod method);

struct LegIkOptions {
  // A target counts as reached when |FK(q) - target| <= reach_tolerance [m].
  double reach_tolerance = 1e-9;
  // Bounded Levenberg-Marquardt refinement used after a clamp (unreachable or limits).
  int max_refine_iterations = 100;
  // Numeric fallback (Ceres): iterations per start.
  int max_numeric_iterations = 200;
  // When the refined answer ends against a joint limit, also refine from the
  // other closed-form branches and a few fixed starts, and keep the closest.
  bool multi_start = true;
  // Skip the closed form even where it applies (for tests and comparisons).
  bool force_numeric = false;
};

struct LegIkResult {
  // The target lies outside the chain's workspace (ignoring joint limits).
  bool unreachable = false;
  // At least one joint was held at a limit to produce the answer.
  bool limit_clamped = false;
  // |FK(q) - target| [m] of the returned q.
  double distance = 0.0;
  bool reached() const { return !unreachable && !limit_clamped; }
};

class LegIk {
 public:
  // chain: the leg from S to the foot; nominal: nominal joint positions (size
  // n), which choose the solution branch; limits: one per joint (lower/upper
  // used; infinite bounds allowed). Errors name the argument and the value.
  static Result<LegIk> Create(const LegChain& chain, const Eigen::VectorXd& nominal,
                              const std::vector<JointLimits>& limits,
                              const LegIkOptions& options = {});

  int num_joints() const { return kin_.num_joints(); }
  LegIkMethod method() const { return method_; }
  const LegKinematics& kinematics() const { return kin_; }
  const LegVector& nominal() const { return nominal_; }
  const LegVector& lower() const { return lower_; }
  const LegVector& upper() const { return upper_; }

  // Solves for the foot position r_SF_S [m] (in S). q is resized to n.
  // seed: initial guess for the numeric path (default: nominal); ignored by
  // the closed forms, whose branch is fixed by the nominal posture.
  // frames (optional): the joint frames at the returned q (for the
  // differential IK, which then needs no forward kinematics of its own).
  LegIkResult Solve(const Vec3& r_SF_S, LegVector* q, const LegVector* seed = nullptr,
                    LegFrames* frames = nullptr) const;

  // Closed-form geometry (model/leg_ik_closed_form.h), derived from the chain at construction.
  using HaaGeometry = LegClosedFormIk::HaaGeometry;
  using PlanarGeometry = LegClosedFormIk::PlanarGeometry;
  const HaaGeometry& haa_geometry() const { return closed_.haa(); }
  const PlanarGeometry& planar_geometry() const { return closed_.planar(); }
  const LegClosedFormIk& closed_form() const { return closed_; }

 private:
  LegIk(LegKinematics kin) : kin_(std::move(kin)) {}
  // Closed form on the given branches (LegClosedFormIk::Solve); true when clamped.
  bool SolveClosedForm(const Vec3& r_SF_S, double haa_branch, double knee_branch,
                       LegVector* q, double* cos_sin = nullptr) const {
    return closed_.Solve(r_SF_S, haa_branch, knee_branch, q, cos_sin);
  }
  LegIkResult SolveNumeric(const Vec3& r_SF_S, LegVector* q, const LegVector* seed) const;
  // Solve without the frames output; *frames_done when `frames` was filled.
  LegIkResult SolveImpl(const Vec3& r_SF_S, LegVector* q, const LegVector* seed,
                        LegFrames* frames, bool* frames_done) const;
  // Wraps angles near nominal/inside limits; returns true if some joint is outside.
  bool WrapAndCheckLimits(LegVector* q) const;

  LegKinematics kin_;
  LegIkMethod method_ = LegIkMethod::kNumeric;
  LegIkOptions options_;
  LegVector nominal_, lower_, upper_;
  LegClosedFormIk closed_;
};

}  // namespace vertebra
