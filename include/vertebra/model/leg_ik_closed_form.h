// Closed-form position inverse kinematics of one leg, as pure model
// kinematics: the joint positions q [rad] that put the foot point at r_SF_S
// [m], the foot in the frame of the torso segment S that carries the leg.
// Used by the leg IK of ik/ (which adds joint limits and a refinement for
// unreachable targets) and by the joint-space constraint families of problem/.
//
// Two chain shapes have a closed form (recognised once, from the LegChain):
//  - three revolute joints whose 2nd and 3rd axes are parallel and whose 2nd
//    axis is not parallel to the 1st (HAA-HFE-KFE, any frame rotations, axis
//    signs, offsets, knee direction): kHaaHfeKfe;
//  - two revolute joints with parallel axes: kPlanar.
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
// The projection y = (e1, e2)^T (r_AF - c) of the foot on the leg plane is then
// a planar two-link problem with thigh u and shank w (their values at q = 0):
//     |y|^2 = l1^2 + l2^2 + 2 l1 l2 cos(beta),  beta = alpha0 + s q_kfe,
// (s = +-1, KFE axis = s n), beta = +-acos(.), and q_hfe rotates
// u + Rot(beta - alpha0) w onto y. |y| [m] is the planar reach: the leg is
// straight (singular) at |y| = l1 + l2 and folded at |y| = |l1 - l2|.
//
// Branches: the two roots of the lateral circle and the two knee directions;
// Create() picks the ones containing the nominal posture (HaaGeometry::branch,
// PlanarGeometry::branch). No call allocates.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "vertebra/common/spatial.h"
#include "vertebra/model/leg_chain.h"

namespace vertebra {

enum class LegClosedFormKind { kNone, kHaaHfeKfe, kPlanar };

class LegClosedFormIk {
 public:
  // Closed-form HAA-HFE-KFE geometry, derived from the chain.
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

  // Planar reach of a target and its derivative (HAA-HFE-KFE and planar legs).
  struct Reach {
    double value = 0.0;            // [m] |y|, unclamped (also beyond the workspace)
    Eigen::RowVector3d d_r = Eigen::RowVector3d::Zero();  // d|y| / d r_SF_S [m/m]
    // Radial direction in S [m/m]: r_SF_S + lambda * radial keeps q0 and moves y
    // to y + lambda y / |y| exactly, so d_r . radial = 1 (zero where d_r is).
    Vec3 radial = Vec3::Zero();
  };

  LegClosedFormIk() = default;
  // Inspects the chain of `kin` (axes already normalised by LegKinematics).
  // kind() == kNone when no closed form applies. nominal (size n) picks the
  // branches. tolerance [m]: a target on the HAA axis, or off the plane of a
  // two-joint leg, by more than this counts as clamped.
  static LegClosedFormIk Create(const LegKinematics& kin, const Eigen::VectorXd& nominal,
                                double tolerance = 1e-9);

  LegClosedFormKind kind() const { return kind_; }
  const HaaGeometry& haa() const { return haa_; }
  const PlanarGeometry& planar() const { return planar_; }

  // Solves on the given branches (+1 / -1); returns true when a geometric
  // clamp was needed (target outside the workspace: the answer is then the
  // clamped one, finite). q is resized to the chain's size. cos_sin
  // (optional): cos and sin of each returned angle, [c0, s0, c1, s1, ...].
  // Angles are those of atan2/acos, not wrapped near nominal.
  bool Solve(const Vec3& r_SF_S, double haa_branch, double knee_branch, LegVector* q,
             double* cos_sin = nullptr) const;
  // The same on the nominal branches.
  bool Solve(const Vec3& r_SF_S, LegVector* q, double* cos_sin = nullptr) const {
    return Solve(r_SF_S, haa_.branch, planar_.branch, q, cos_sin);
  }

  // Planar reach |y| of r_SF_S on the nominal HAA branch, with its gradient.
  // The gradient follows the implicit function theorem on the lateral-circle
  // equation g(r, q0) = n . r_AF(r, q0) - lateral = 0:
  //   d r_AF / d r = M - (a0 x r_AF) dq0/dr,   M = Rot(a0, -q0) R_S_J0^T,
  //   dq0 / dr = n^T M / (n . (a0 x r_AF)),
  //   d|y| / d r = (y / |y|)^T (e1, e2)^T d r_AF / d r;
  // it is set to zero where it is undefined (|y| = 0, or the lateral circle
  // tangent, n . (a0 x r_AF) = 0). radial = M^T (e1, e2) y / |y|: a move along it
  // changes r_AF by (e1, e2) y / |y|, which is normal to n, so the lateral-circle
  // equation (hence q0) is unchanged and y moves along itself.
  Reach CalcReach(const Vec3& r_SF_S) const;

 private:
  bool SolveHaaHfeKfe(const Vec3& r_SF_S, double haa_branch, double knee_branch, LegVector* q,
                      double* cos_sin) const;
  bool SolvePlanar(const Vec3& r_AF_A, double knee_branch, double* q_hfe, double* q_kfe,
                   double* cos_sin) const;

  LegClosedFormKind kind_ = LegClosedFormKind::kNone;
  int n_ = 0;
  double tolerance_ = 1e-9;
  double nominal0_ = 0.0;  // [rad] nominal HAA angle (used when the target is on the HAA axis)
  HaaGeometry haa_;
  PlanarGeometry planar_;
};

}  // namespace vertebra
