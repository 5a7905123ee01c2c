// Options of the joint-space constraint families (problem file block
// `joint_limits:`). Four families are ON by default (leg_swing_torque is off) and apply wherever the
// URDF gives the limit; a problem file turns each off (`leg_position: false`, ...)
// and scales the limits. The default effort_scale 0.9 plans with 90 % of each URDF
// effort, because the stance leg torque is that of massless legs (-J^T f) and
// the full-body inverse dynamics of `vertebra-ik` adds the legs' own weight and
// inertia (measured in config/problems/README.md, "joint_limits"); the swing-leg
// family (leg_swing_torque_constraint.h) includes them.
//
// The options are rows of the one option table (problem_options.h includes
// VERTEBRA_JOINT_LIMIT_OPTIONS after VERTEBRA_PROBLEM_OPTIONS): the loader,
// validation, YAML emitter, plan.json echo and README table all come from it.
// Adding one: one line below, then regenerate the README table.
#pragma once

namespace vertebra {

// Units: rad, rad/s, N m; "" = dimensionless. Bounds are option_bounds constructors
// (problem_options.h). Reachability: the thigh-shank angle beta stays in
// [min_knee_bend, pi - min_knee_bend] (|beta|), i.e. the planar hip-foot distance |y| in
// [sqrt(l1^2 + l2^2 - 2 l1 l2 cos b), sqrt(l1^2 + l2^2 + 2 l1 l2 cos b)], b = min_knee_bend;
// away from the straight leg the IK Jacobian J is invertible: |J^-1| grows like
// 1 / (l sin beta), so 0.2 rad bounds it by about 5 / l. Dense tolerances are
// absolute, in natural units.
// clang-format off
#define VERTEBRA_JOINT_LIMIT_OPTIONS(X) \
  X(bool, leg_position, "joint_limits.leg_position", true, "", Any(), \
    "`leg_joint_position`: q = IK(r_SF_S) inside the URDF position limits, and the planar hip-foot reach inside its bounds") \
  X(bool, leg_velocity, "joint_limits.leg_velocity", true, "", Any(), \
    "`leg_joint_velocity`: \\|J(q)^-1 v_SF_S\\| <= URDF velocity * `velocity_scale`") \
  X(bool, leg_torque, "joint_limits.leg_torque", true, "", Any(), \
    "`leg_joint_torque`: \\|J(q)^T f_S\\| <= URDF effort * `effort_scale` (legs massless)") \
  X(bool, leg_swing_torque, "joint_limits.leg_swing_torque", false, "", Any(), \
    "`leg_swing_torque`: Newton-Euler torque of a swing leg's links (their own inertia and weight, the torso's motion) <= URDF effort * `effort_scale`; off by default (on, the shipped trot, terrain_flat and terrain_chimney end infeasible or at the time limit)") \
  X(bool, torso_torque, "joint_limits.torso_torque", true, "", Any(), \
    "`torso_joint_torque`: Newton-Euler torque of each torso joint over the segments it carries <= effort * `effort_scale`") \
  X(double, effort_scale, "joint_limits.effort_scale", 0.9, "", PositiveAtMost(100.0), \
    "multiplies every URDF effort (leg and torso); > 1 allows more torque than the URDF; the default 0.9 keeps 10 % for what the stance family's massless-leg torque leaves out (the stance legs' own weight and inertia: on the default plan the full-body torque of `vertebra-ik` is up to 4 % above it; swing legs have `leg_swing_torque`)") \
  X(double, velocity_scale, "joint_limits.velocity_scale", 1.0, "", PositiveAtMost(100.0), \
    "multiplies every leg URDF velocity") \
  X(double, position_margin, "joint_limits.position_margin", 0.0, "rad", Range(0.0, 0.5), \
    "kept inside each leg URDF position limit") \
  X(double, min_knee_bend, "joint_limits.min_knee_bend", 0.2, "rad", Range(0.01, 1.0), \
    "reach bound: the thigh-shank angle stays in [b, pi - b], away from the straight-leg singularity where J^-1 grows like 1 / sin(angle)") \
  X(double, dense_tol_position, "joint_limits.dense_tolerance.position", 5e-3, "rad", PositiveAtMost(1.0), \
    "dense-check tolerance of `leg_joint_position` (m for the reach)") \
  X(double, dense_tol_velocity, "joint_limits.dense_tolerance.velocity", 0.1, "rad/s", PositiveAtMost(100.0), \
    "dense-check tolerance of `leg_joint_velocity` (about 1 % of spot_articulated's 12 rad/s)") \
  X(double, dense_tol_torque, "joint_limits.dense_tolerance.torque", 1.0, "N m", PositiveAtMost(1e4), \
    "dense-check tolerance of `leg_joint_torque` and `torso_joint_torque` (about 2 % of the 45 N m hip effort, 1 % of the 115 N m knee; bound 1.5 m / 3 s overshoots by 0.53 N m between points after 4 mesh refinements)")
// clang-format on

struct JointLimitConfig {
#define VERTEBRA_JOINT_LIMIT_FIELD(type, member, path, default_value, unit, bounds, doc) type member = default_value;
  VERTEBRA_JOINT_LIMIT_OPTIONS(VERTEBRA_JOINT_LIMIT_FIELD)
#undef VERTEBRA_JOINT_LIMIT_FIELD

  bool any() const { return leg_position || leg_velocity || leg_torque || leg_swing_torque || torso_torque; }
};

}  // namespace vertebra
