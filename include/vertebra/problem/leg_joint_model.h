// One leg as the joint-space families see it: the closed-form IK
// (model/leg_ik_closed_form.h), the foot Jacobian and its inverse, and the
// URDF limits with the problem's scales (joint_limit_config.h).
//
// Inverse Jacobian. q = IK(r_SF_S) solves FK(q) = r_SF_S, so by the implicit
// function theorem dq/dr = J(q)^-1 wherever J is invertible. The reach bound
// (|beta| >= min_knee_bend) keeps feasible points away from the straight leg,
// where det J = 0. Iterates the optimizer visits outside the workspace (the IK
// clamps: FK(q) != r) or at a near-singular J (2 |det J| / |J|_F^2, a lower
// bound of its smallest singular value, below 0.01 m/rad) get the damped inverse
// J^T (J J^T + lambda^2 1)^-1 with lambda = 0.02 m/rad instead, a finite
// descent direction; there the Jacobian of the q-dependent rows is an
// approximation (the reach rows, whose own Jacobian stays exact, are what
// pulls such a point back).
//
// Beyond the reach bounds. A target whose planar reach |y| is outside
// [reach_min, reach_max] is first moved along the reach's radial direction w
// (leg_ik_closed_form.h: q0 and the direction of y stay, |y| becomes the
// nearest bound R) to r' = r - (|y| - R) w, and q = IK(r') with J, J^-1 at q.
// The leg is then bent by min_knee_bend, J is invertible and the q-dependent
// rows stay finite and continuous across the bound. Their derivative is
//   dq/dr = J^-1 P,  P = 1 - w (d|y|/dr)(r')   (d|y|/dr w = 1),
// i.e. the radial part is removed and the knee row is exactly zero (on the bound
// the knee angle is fixed); the other rows leave out terms of first order in
// |y| - R (exact on the bound). The reach rows, exact everywhere, pull the foot
// back. Inside the bounds P = 1 and dq/dr = J^-1 exactly.
//
// Only three-joint HAA-HFE-KFE legs (square J) get the families; Make returns
// nothing for other legs (the leg IK in ik/ still handles them after the plan).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "vertebra/model/leg_chain.h"
#include "vertebra/model/leg_ik_closed_form.h"
#include "vertebra/model/robot_model.h"
#include "vertebra/problem/joint_limit_config.h"

namespace vertebra {

// One inequality row of a joint-space family: c = sign * x[index] + offset <= 0
// (index -1: the reach |y|).
struct LimitRow {
  int index = 0;
  double sign = 1.0;
  double offset = 0.0;
};

// Rows for |x[i]| <= limit[i], i < n: two per finite limit (+x - limit, -x - limit).
std::vector<LimitRow> SymmetricLimitRows(const Eigen::Vector3d& limit, int n);

// Residual scale of the joint torque families [N m per residual unit]: the
// torque of the robot's weight at its nominal base height, m g h0 (251 N m for
// spot_articulated). The force families are scaled by m g (contact_force_constraint.h)
// and tau = -J^T f with |J| about h0, so a torque row weighs like the force rows
// it comes from. Measured with all four families on (effort_scale 1, threads 1,
// 30 inner iterations per outer): with 10 N m the rigid bound 1.5 m / 3 s and the
// anymal_c trot 2 m / 3 s ended infeasible after 40 outer iterations (59/1763 and
// 40/1200 outer/inner); with 250 N m both succeed (14/343 and 9/205).
double JointTorqueScale(const RobotModel& model);

struct LegJointModel {
  static std::optional<LegJointModel> Make(const RobotModel& model, int foot, const JointLimitConfig& config);

  int foot = 0;
  int n = 0;                          // 3
  std::array<int, 3> joint{};         // indices into RobotModel::joints()
  LegKinematics kin;
  LegClosedFormIk ik;
  Eigen::Vector3d nominal, lower, upper;  // [rad]; lower/upper with position_margin (may be infinite)
  Eigen::Vector3d velocity, effort;       // [rad/s], [N m], scaled (may be infinite)
  double reach_min = 0.0, reach_max = 0.0;  // [m] bounds on the planar reach |y|

  struct State {
    LegVector q;
    LegFrames frames;
    LegJacobian J;
    Mat3 J_inv = Mat3::Identity();  // exact or damped inverse (see above)
    Mat3 dq_dr = Mat3::Identity();  // J_inv P: dq / d r_SF_S [rad/m] (P = 1 within the reach bounds)
    bool projected = false;         // the target was moved onto a reach bound first (above)
    bool exact = true;              // J_inv is the exact inverse at the target, within the reach bounds
    bool invertible = true;         // J_inv is the exact inverse of J (not the damped one)
    LegClosedFormIk::Reach reach;
  };
  // q (each angle wrapped to within pi of nominal), frames, J, J^-1, dq/dr and
  // the reach (of r_SF_S itself, unprojected).
  void Solve(const Vec3& r_SF_S, State* state) const;

 private:
  explicit LegJointModel(LegKinematics k) : kin(std::move(k)) {}
};

}  // namespace vertebra
