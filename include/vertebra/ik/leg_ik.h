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

  // Closed-form HAA-HFE-KFE geometry, derived from the chain at construction.
  struct HaaGeometry {
    Eigen::Isometry3d X_S_J0 = Eigen::Isometry3d::Identity();  // joint-0 frame in S
    Vec3 axis = Vec3::UnitX();  // HAA axis a0, unit, in the joint-0 frame
    double branch = 1.0;        // +1 / -1: root of the offset circle at nominal
  };
  // The planar two-link problem in a frame A (after HAA, or S for 2-joint legs).
  struct PlanarGeometry {
    Vec3 c = Vec3::Zero();      // [m] HFE origin in A
    Vec3 n = Vec3::UnitY();     // unit HFE axis in A (normal of the leg plane)
    Vec3 e1 = Vec3::UnitX();    // in-plane basis, e1 x e2 = n
    Vec3 e2 = Vec3::UnitZ();
    double lateral = 0.0;       // [m] n . r_AF: constant foot offset along n
    Eigen::Vector2d thigh = Eigen::Vector2d::Zero();  // [m] HFE -> KFE at q = 0, in (e1, e2)
    Eigen::Vector2d shank = Eigen::Vector2d::Zero();  // [m] KFE -> foot at q = 0
    double l1 = 0.0, l2 = 0.0;  // [m] |thigh|, |shank|
    double alpha0 = 0.0;        // [rad] angle from thigh to shank at KFE = 0
    double cos_alpha0 = 1.0, sin_alpha0 = 0.0;  // of alpha0
    double kfe_sign = 1.0;      // +1 when the KFE axis equals n, -1 when opposite
    double branch = 1.0;        // +1 / -1: side the knee bends to at nominal
  };
  const HaaGeometry& haa_geometry() const { return haa_; }
  const PlanarGeometry& planar_geometry() const { return planar_; }

 private:
  LegIk(LegKinematics kin) : kin_(std::move(kin)) {}
  // Closed forms; return true when a geometric clamp was needed (unreachable).
  // branch arguments are +1 / -1 (see HaaGeometry::branch, PlanarGeometry::branch).
  // cos_sin (optional): cos and sin of each returned angle, [c0, s0, c1, s1, ...].
  bool SolveClosedForm(const Vec3& r_SF_S, double haa_branch, double knee_branch,
                       LegVector* q, double* cos_sin = nullptr) const;
  bool SolveHaaHfeKfe(const Vec3& r_SF_S, double haa_branch, double knee_branch,
                      LegVector* q, double* cos_sin) const;
  bool SolvePlanar(const Vec3& r_AF_A, double knee_branch, double* q_hfe, double* q_kfe,
                   double* cos_sin) const;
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
  HaaGeometry haa_;
  PlanarGeometry planar_;
};

}  // namespace vertebra
