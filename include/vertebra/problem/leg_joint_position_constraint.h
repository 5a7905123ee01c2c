// Leg joint position limits and reachability at one time. With r = r_SF_S
// (foot_in_segment.h) and q = IK(r) (leg_joint_model.h), per joint i with
// finite limits and for the planar reach |y| (leg_ik_closed_form.h):
//   c = (q_i - q_max,i) / s,  (q_min,i - q_i) / s,
//       (|y| - reach_max) / s, (reach_min - |y|) / s        <= 0,  s = 0.1 rad | m
// q_min/max: the URDF limits moved inward by joint_limits.position_margin;
// reach bounds from joint_limits.min_knee_bend (joint_limit_config.h).
// Jacobian: dq/dx = J^-1 dr/dx (implicit function theorem on FK(q) = r; beyond
// the reach bounds J^-1 P, leg_joint_model.h),
// d|y|/dx = (d|y|/dr) dr/dx with d|y|/dr from LegClosedFormIk::CalcReach;
// dr/dx from FootInSegment. Blocks: base position and Euler nodes, torso
// nodes, the foot's blocks at t. No allocation in Evaluate.
#pragma once

#include <memory>
#include <vector>

#include "vertebra/problem/constraint.h"
#include "vertebra/problem/foot_in_segment.h"
#include "vertebra/problem/leg_joint_model.h"

namespace vertebra {

class LegJointPositionConstraint final : public Constraint {
 public:
  static constexpr double kScale = 0.1;  // [rad | m] per residual unit
  LegJointPositionConstraint(const RobotModel& model, std::shared_ptr<const LegJointModel> leg, Trajectory* trajectory,
                             double t);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;
  // Whether the foot is inside the leg's workspace at these parameters (the IK
  // reaches it and J is invertible: the Jacobian above is then exact).
  bool InsideWorkspace(double const* const* parameters) const;

 private:
  std::shared_ptr<const LegJointModel> leg_;
  std::vector<LimitRow> rows_;
  FootInSegment kin_;
  mutable LegJointModel::State state_;
};

}  // namespace vertebra
