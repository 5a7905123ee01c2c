// Options of the joint-space constraint families (problem file block
// `joint_limits:`, documented in config/problems/README.md). Each family applies
// wherever the URDF gives the limit once turned on. They are OFF by default for
// now: with them on, the headline bound, the rigid bound 1.5 m, the rigid and
// ANYmal trots of the dense-consistency tests and a service deadline test stop
// converging within their budgets (measured; see config/problems/README.md). Kept in one struct with one loader so that the option table
// can take it over as a unit.
#pragma once

#include <string>

#include "vertebra/common/status.h"

namespace YAML {
class Node;
}

namespace vertebra {

struct JointLimitConfig {
  bool leg_position = false;   // leg joint position limits and reachability (family leg_joint_position)
  bool leg_velocity = false;   // leg joint velocity limits (leg_joint_velocity)
  bool leg_torque = false;     // leg joint torque limits, massless legs (leg_joint_torque)
  bool torso_torque = false;   // torso joint torque limits, Newton-Euler (torso_joint_torque)
  double effort_scale = 1.0;     // limit = URDF effort * effort_scale (> 1 allows more torque)
  double velocity_scale = 1.0;   // limit = URDF velocity * velocity_scale
  double position_margin = 0.0;  // [rad] kept inside each URDF leg position limit
  // Reachability: the thigh-shank angle beta stays in [min_knee_bend, pi - min_knee_bend]
  // (|beta|), i.e. the planar hip-foot distance |y| in
  // [sqrt(l1^2 + l2^2 - 2 l1 l2 cos b), sqrt(l1^2 + l2^2 + 2 l1 l2 cos b)], b = min_knee_bend.
  // Away from the straight leg the IK Jacobian J is invertible: |J^-1| grows
  // like 1 / (l sin beta), so 0.2 rad bounds it by about 5 / l.
  double min_knee_bend = 0.2;    // [rad]
  // Dense check tolerances (natural units, absolute): about 1% of spot_articulated's
  // smallest velocity limit (12 rad/s) and 2% of its smallest effort (45 N m; 1% of
  // the 115 N m knee). Measured: bound 1.5 m / 3 s overshoots the hip effort by
  // 0.53 N m between constraint points after 4 mesh refinements.
  double dense_tol_position = 5e-3;  // [rad] joint position (and [m] reach) excess
  double dense_tol_velocity = 0.1;   // [rad/s]
  double dense_tol_torque = 1.0;     // [N m] leg and torso joints

  bool any() const { return leg_position || leg_velocity || leg_torque || torso_torque; }
  // Messages name the field (joint_limits.<key>).
  Status Validate() const;
};

// Applies a `joint_limits:` mapping on top of `config`; `file` names the
// source in errors. Unknown keys are errors.
Status ParseJointLimitConfig(const YAML::Node& node, const std::string& file, JointLimitConfig* config);

}  // namespace vertebra
